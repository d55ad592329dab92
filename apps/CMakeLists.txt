# The swc command line: apps/swc/main.cc and one small file per subcommand.
file(GLOB SWC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/swc/*.cc)
add_executable(swc_cli ${SWC_APP_SOURCES})
set_target_properties(swc_cli PROPERTIES OUTPUT_NAME swc)
target_link_libraries(swc_cli PRIVATE swc::swc CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(swc_cli PRIVATE -Wall -Wextra)
install(TARGETS swc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The scalar peak of `swc bench` measures scalar arithmetic: its loops must not be vectorised.
swc_precompile_headers(swc_cli ${SWC_PCH_STD} <CLI/CLI.hpp> <fmt/format.h> <nlohmann/json.hpp>)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/swc/bench_peak_scalar.cc PROPERTIES
  COMPILE_OPTIONS "-fno-tree-vectorize;-fno-tree-slp-vectorize" SKIP_PRECOMPILE_HEADERS ON)
