# Unit tests: every tests/<layer>/*_test.cc goes into one GoogleTest binary, registered with CTest.
# CLI tests (tests/cli/) run build/bin/swc and are added by tests/cli/CMakeLists.txt.
file(GLOB_RECURSE SWC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(swc_tests ${SWC_TEST_SOURCES})
target_include_directories(swc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swc_tests PRIVATE swc::swc GTest::gtest GTest::gtest_main)
# -O1, not the build type's -O3: the unit tests build about a quarter faster (CI runs a cold
# build), and give the same bits (IEEE arithmetic as written: -ffp-contract=off, no fast-math);
# the library code they exercise keeps its own flags.
target_compile_options(swc_tests PRIVATE ${SWC_WARNINGS} -O1)
swc_precompile_headers(swc_tests ${SWC_PCH_STD} <gtest/gtest.h>)
include(GoogleTest)
gtest_discover_tests(swc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The five-link robot against an independent SymPy derivation (tests/models/five_link_oracle.py):
# the fixture writes the oracle's JSON into the build tree, then the FiveLinkOracle.* GoogleTests
# run once more with SWC_FIVE_LINK_ORACLE pointing at it. (Their discovered copies, run without the
# variable, skip.) python3-sympy comes from scripts/setup; without it the fixture fails, loudly.
find_program(SWC_PYTHON3 python3 REQUIRED)
set(SWC_FIVE_LINK_ORACLE_JSON ${CMAKE_CURRENT_BINARY_DIR}/models/five_link_oracle.json)
add_test(NAME models.five_link_oracle.generate
         COMMAND ${SWC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/models/five_link_oracle.py
                 --out ${SWC_FIVE_LINK_ORACLE_JSON})
set_tests_properties(models.five_link_oracle.generate PROPERTIES FIXTURES_SETUP five_link_oracle
                                                                 TIMEOUT 120)
add_test(NAME models.five_link_oracle.compare
         COMMAND $<TARGET_FILE:swc_tests> --gtest_filter=FiveLinkOracle.*)
set_tests_properties(models.five_link_oracle.compare PROPERTIES
                     FIXTURES_REQUIRED five_link_oracle TIMEOUT 120
                     ENVIRONMENT SWC_FIVE_LINK_ORACLE=${SWC_FIVE_LINK_ORACLE_JSON})
# The plot scripts of the speed study (analysis/five_link_anim.py, analysis/speed.py) on a synthetic
# five-link gait (tests/analysis/five_link_plots_test.py): the stance foot reconstructed from the
# CoM, the GIF's frame count, the figures and the report fragment. They run on Debian's python3
# (python3-matplotlib, -numpy, -pil from scripts/setup), as scripts/demo runs them.
find_program(SWC_PLOT_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SWC_PLOT_PYTHON3)
  set(SWC_PLOT_PYTHON3 ${SWC_PYTHON3})
endif()
foreach(part anim speed)
  add_test(NAME analysis.five_link_plots.${part}
           COMMAND ${SWC_PLOT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/analysis/five_link_plots_test.py
                   --part=${part})
  set_tests_properties(analysis.five_link_plots.${part} PROPERTIES TIMEOUT 120 LABELS analysis)
endforeach()
# ... and their closed-form CoM height against the swc executable's five-link model (E at rest).
if(SWC_BUILD_APPS)
  add_test(NAME analysis.five_link_plots.com
           COMMAND ${SWC_PLOT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/analysis/five_link_plots_test.py
                   --part=com --swc=$<TARGET_FILE:swc_cli>)
  set_tests_properties(analysis.five_link_plots.com PROPERTIES TIMEOUT 120 LABELS analysis)
  # The commands of README.md and docs/*.md run, the numbers they show compared with what the
  # binary prints (scripts/check-docs; the slow ones only by hand, with --all).
  add_test(NAME docs.check_fast
           COMMAND ${SWC_PLOT_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check-docs --fast
                   --swc $<TARGET_FILE:swc_cli>)
  set_tests_properties(docs.check_fast PROPERTIES TIMEOUT 300 LABELS docs)
endif()
# The per-ISA step kernels define no symbol that baseline code could bind to (the script says why),
# and the check rejects a baseline object (it can fail).
add_test(NAME integrate.batch_kernel_symbols
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integrate/batch_kernel_symbols_test.sh
                 "$<FILTER:$<TARGET_OBJECTS:swc>,INCLUDE,batch_kernel_>")
add_test(NAME integrate.batch_kernel_symbols.self_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integrate/batch_kernel_symbols_test.sh --self-test
                 "$<FILTER:$<TARGET_OBJECTS:swc>,INCLUDE,batch_options>")
set_tests_properties(integrate.batch_kernel_symbols integrate.batch_kernel_symbols.self_test
                     PROPERTIES TIMEOUT 60)
# The same probe against the library of this build, and the byte comparison (portable/).
add_executable(swc_native_probe ${CMAKE_CURRENT_SOURCE_DIR}/portable/probe.cc)
target_link_libraries(swc_native_probe PRIVATE swc::swc)
add_test(NAME portable.probe_equals_native
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/portable/compare.sh
                 $<TARGET_FILE:swc_native_probe> $<TARGET_FILE:swc_portable_probe>)
set_tests_properties(portable.probe_equals_native PROPERTIES TIMEOUT 120)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt AND SWC_BUILD_APPS)
  add_subdirectory(cli)
endif()
# The find_package(swc) consumer: installs this build into a temporary prefix and builds against it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/package/CMakeLists.txt)
  add_subdirectory(package)
endif()
# Compile-time checks: a translation unit that must not compile, built by a CTest test that passes
# only when the compiler prints the static_assert's message, beside a control build of the same
# file that must compile. Not part of `all`; the tests build them (-O0, a few seconds each) and
# hold a resource lock, since both run ninja in this build tree.
function(swc_compile_check name source type)
  add_library(${name} OBJECT EXCLUDE_FROM_ALL ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE swc::swc)
  target_compile_definitions(${name} PRIVATE SWC_CLASSIFIER_TYPE=${type})
  target_compile_options(${name} PRIVATE -O0)
  add_test(NAME compile_fail.${name}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${name})
  set_tests_properties(compile_fail.${name} PROPERTIES RESOURCE_LOCK swc_build_tree
                                                       LABELS compile TIMEOUT 300 ${ARGN})
endfunction()
swc_compile_check(batch_bool_classifier compile_fail/batch_bool_classifier.cc bool
                  PASS_REGULAR_EXPRESSION "the classifier returns bool")
swc_compile_check(batch_char_classifier_control compile_fail/batch_bool_classifier.cc char)
# The five-link orbit tests read data/models/ (the compass model files) from the source tree.
set_source_files_properties(hybrid/five_link_rigid_leg_system_test.cc PROPERTIES
                            COMPILE_DEFINITIONS SWC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The tree-model tests read data/models/*_tree.json (and the compass they stand for) from the
# source tree.
set_source_files_properties(io/tree_model_file_test.cc models/tree_robot_test.cc registry/orbit_ops_test.cc
                            registry/registry_test.cc
                            hybrid/tree_system_test.cc PROPERTIES
                            COMPILE_DEFINITIONS SWC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
