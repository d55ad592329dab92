# Unit tests: every tests/<layer>/*_test.cc goes into one GoogleTest binary, registered with CTest.
# CLI tests (tests/cli/) run build/bin/swc and are added by tests/cli/CMakeLists.txt.
file(GLOB_RECURSE SWC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(swc_tests ${SWC_TEST_SOURCES})
target_include_directories(swc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swc_tests PRIVATE swc::swc GTest::gtest GTest::gtest_main)
target_compile_options(swc_tests PRIVATE -Wall -Wextra)
include(GoogleTest)
gtest_discover_tests(swc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt AND SWC_BUILD_APPS)
  add_subdirectory(cli)
endif()
# The find_package(swc) consumer: installs this build into a temporary prefix and builds against it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/package/CMakeLists.txt)
  add_subdirectory(package)
endif()
