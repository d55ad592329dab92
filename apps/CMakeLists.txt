# The swc command line: apps/swc/main.cc and one small file per subcommand.
file(GLOB SWC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swc/*.cc)
# The subcommands are compiled at -O2: their heavy numerics run in the library, which keeps -O3,
# and what they instantiate themselves (one run of an integrator in simulate) compiles in a third
# less time with the same bits (IEEE arithmetic as written: -ffp-contract=off, no fast-math). The
# benchmark, which times its own loops, is an executable of its own at the build type's -O3 (swc-bench,
# bench/harness/; `swc bench` execs it). The precompiled headers carry the optimisation level they
# were built with, so each executable has its own.
set(SWC_APP_PCH ${SWC_PCH_STD} <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp>)
# What swc and swc-bench share, compiled once: the command-line helpers (common.h: options,
# Context, exit codes, output checks) and the one mapping of the SWC flags onto the five-link
# closed loop (simulate_five_link_swc.h), through which swc-bench's five_link_swc workload builds
# its loop. Two files: they parse the third-party headers themselves (no precompiled header).
set(SWC_APP_SHARED_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/swc/common.cc
                           ${CMAKE_CURRENT_SOURCE_DIR}/swc/simulate_five_link_swc.cc)
list(REMOVE_ITEM SWC_APP_SOURCES ${SWC_APP_SHARED_SOURCES})
add_library(swc_cli_common STATIC ${SWC_APP_SHARED_SOURCES})
target_include_directories(swc_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/swc)
target_link_libraries(swc_cli_common PUBLIC swc::swc CLI11::CLI11 nlohmann_json::nlohmann_json
                                            fmt::fmt)
target_compile_options(swc_cli_common PRIVATE ${SWC_WARNINGS} -O2)

add_executable(swc_cli ${SWC_APP_SOURCES})
set_target_properties(swc_cli PROPERTIES OUTPUT_NAME swc)
target_link_libraries(swc_cli PRIVATE swc_cli_common swc::swc CLI11::CLI11
                                      nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(swc_cli PRIVATE ${SWC_WARNINGS} -O2)
# Shipped data files (swc scenario's default model) are found beside an installed swc, else in
# the source tree this build was configured from (apps/swc/common.h: shipped_data_file).
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/swc/common.cc APPEND PROPERTY COMPILE_DEFINITIONS
             SWC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/models DESTINATION ${CMAKE_INSTALL_DATADIR}/swc)
swc_precompile_headers(swc_cli ${SWC_APP_PCH})
install(TARGETS swc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# swc-bench, beside swc in build/bin and when installed (bench/harness/CMakeLists.txt).
add_subdirectory(${PROJECT_SOURCE_DIR}/bench/harness ${CMAKE_CURRENT_BINARY_DIR}/bench-harness)
