# swc-bench: the throughput benchmark (bench_command.h), an executable of its own beside swc
# (build/bin/, and installed into the same bin/); `swc bench ARGS` execs it (apps/swc/bench.h).
# Added from apps/CMakeLists.txt: it links swc's command-line helpers (swc_cli_common:
# apps/swc/common.h, the SWC flags-to-config mapping of simulate_five_link_swc.h) and shares the
# header apps/swc/bench_util.h with `swc convergence`.
# It times its own loops, so its files are compiled at the build type's -O3 (swc's own at -O2),
# with their own precompiled headers.
file(GLOB SWC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(swc-bench ${SWC_BENCH_SOURCES})
target_link_libraries(swc-bench PRIVATE swc_cli_common swc::swc CLI11::CLI11
                                        nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(swc-bench PRIVATE ${SWC_WARNINGS})
swc_precompile_headers(swc-bench ${SWC_APP_PCH})
# The scalar peak measures scalar arithmetic: its loops must not be vectorised.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bench_peak_scalar.cc PROPERTIES
  COMPILE_OPTIONS "-fno-tree-vectorize;-fno-tree-slp-vectorize" SKIP_PRECOMPILE_HEADERS ON)
install(TARGETS swc-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
