# A hybrid system written outside the library: builds in the swc tree (SWC_BUILD_EXAMPLES) or on
# its own against an installed swc (cmake -S examples/vibrating_table -B b -DCMAKE_PREFIX_PATH=...).
cmake_minimum_required(VERSION 3.25)
project(vibrating_table LANGUAGES CXX)
if(NOT TARGET swc::swc)
  find_package(swc REQUIRED)
endif()
add_executable(vibrating_table main.cc)
target_link_libraries(vibrating_table PRIVATE swc::swc)
if(BUILD_TESTING)
  # Exits non-zero when any figure disagrees with its closed form beyond the stated tolerance.
  add_test(NAME examples.vibrating_table COMMAND vibrating_table)
  set_tests_properties(examples.vibrating_table PROPERTIES TIMEOUT 120 LABELS examples)
endif()
