# The swc command line: apps/swc/main.cc and one small file per subcommand.
file(GLOB SWC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swc/*.cc)
# `swc bench` times its own loops: its files are compiled at the build type's -O3 (an object
# library with its own precompiled headers). The other subcommands are compiled at -O2: their heavy
# numerics mostly run in the library, which keeps -O3, and what they instantiate themselves (one
# run of an integrator in simulate, the tree robot's twelve sizes) compiles in a third less time
# (simulate_tree.cc: 165 -> 110 s) with the same bits (IEEE arithmetic as written:
# -ffp-contract=off, no fast-math). The precompiled headers carry the optimisation level they were
# built with, so each group has its own.
file(GLOB SWC_APP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swc/bench*.cc)
list(REMOVE_ITEM SWC_APP_SOURCES ${SWC_APP_BENCH_SOURCES})
set(SWC_APP_PCH ${SWC_PCH_STD} <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp>)
add_library(swc_cli_bench OBJECT ${SWC_APP_BENCH_SOURCES})
target_link_libraries(swc_cli_bench PRIVATE swc::swc CLI11::CLI11 nlohmann_json::nlohmann_json
                                            fmt::fmt)
target_compile_options(swc_cli_bench PRIVATE ${SWC_WARNINGS})
swc_precompile_headers(swc_cli_bench ${SWC_APP_PCH})
# The scalar peak of `swc bench` measures scalar arithmetic: its loops must not be vectorised.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/swc/bench_peak_scalar.cc PROPERTIES
  COMPILE_OPTIONS "-fno-tree-vectorize;-fno-tree-slp-vectorize" SKIP_PRECOMPILE_HEADERS ON)

add_executable(swc_cli ${SWC_APP_SOURCES})
set_target_properties(swc_cli PROPERTIES OUTPUT_NAME swc)
target_link_libraries(swc_cli PRIVATE swc_cli_bench swc::swc CLI11::CLI11
                                      nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(swc_cli PRIVATE ${SWC_WARNINGS} -O2)
# Shipped data files (swc scenario's default model) are found beside an installed swc, else in
# the source tree this build was configured from (apps/swc/common.h: shipped_data_file).
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/swc/common.cc APPEND PROPERTY COMPILE_DEFINITIONS
             SWC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/models DESTINATION ${CMAKE_INSTALL_DATADIR}/swc)
swc_precompile_headers(swc_cli ${SWC_APP_PCH})
install(TARGETS swc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
