# The swc library: public headers in include/swc/<layer>/, sources in src/<layer>/.
file(GLOB_RECURSE SWC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(swc ${SWC_SOURCES})
add_library(swc::swc ALIAS swc)
target_include_directories(swc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(swc PUBLIC cxx_std_20)
target_link_libraries(swc
  PUBLIC Eigen3::Eigen Ceres::ceres xsimd Threads::Threads
  PRIVATE SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
          SUNDIALS::sunlinsoldense_shared NLopt::nlopt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:fmt::fmt>)
target_compile_options(swc PRIVATE -Wall -Wextra -Wpedantic)
# Eigen's fixed-size objects are aligned to what the compiler flags allow (16 bytes for SSE2,
# 32 for AVX, 64 for AVX-512), which changes the layout of every public struct that holds one.
# Fixing the bound here makes the layouts the same in the library and in a consumer compiled
# with any -march (Eigen: EIGEN_MAX_ALIGN_BYTES, EIGEN_MAX_STATIC_ALIGN_BYTES).
target_compile_definitions(swc PUBLIC EIGEN_MAX_ALIGN_BYTES=32 EIGEN_MAX_STATIC_ALIGN_BYTES=32)
# Arithmetic as written: GCC contracts a*b+c into fused multiply-adds wherever its inliner
# happens to see both (the C++ default is -ffp-contract=fast), which makes a trajectory's bits
# depend on the SIMD width and the translation unit. The kernels that want FMA call it
# explicitly (xsimd's sin/cos), so results are reproducible across widths and builds.
target_compile_options(swc PUBLIC -ffp-contract=off)
target_compile_definitions(swc PUBLIC SWC_VERSION="${PROJECT_VERSION}")
