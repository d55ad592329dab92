# The portable configuration inside every build: tests/portable/probe.cc compiled twice —
# swc_portable_probe for the baseline instruction set (this directory is added before the build
# tree's -march=native, so its targets never see it) from the library sources a batched compass and
# five-link run need, with the per-ISA step kernels compiled as the library compiles them; and
# swc_native_probe against the library itself. CTest compares their output byte for byte
# (hex floats of every final state). It is what -DSWC_NATIVE=OFF builds, on the code paths that
# differ between the two configurations: run-time dispatch to the library's kernels, and the lane
# logic and scalar path compiled for the baseline.
set(src ${PROJECT_SOURCE_DIR}/lib/src)
# The kernels of the two systems, generated from their registration lines as the library generates
# them (cmake/SwcKindSystems.cmake), with swc/kind_kernels.h, which integrate/batch.h includes.
include(${PROJECT_SOURCE_DIR}/cmake/SwcKindSystems.cmake)
file(GLOB SWC_KIND_FILES CONFIGURE_DEPENDS ${src}/registry/kinds/*.cc)
swc_scan_kind_systems(${SWC_KIND_FILES})
swc_kind_headers(${CMAKE_CURRENT_BINARY_DIR}/generated/include)
swc_kind_kernel_sources(SWC_PROBE_KERNELS ${CMAKE_CURRENT_BINARY_DIR}/generated CompassSystem
                        FiveLinkSystem)
set(SWC_PROBE_SOURCES
    probe.cc
    ${src}/core/parallel.cc ${src}/core/simd.cc ${src}/core/validate.cc
    ${src}/hybrid/compass_system.cc ${src}/hybrid/five_link_system.cc ${src}/hybrid/guard.cc
    ${src}/integrate/batch_options.cc ${src}/integrate/options.cc
    ${src}/models/compass.cc ${src}/models/five_link.cc ${src}/multibody/tree.cc
    ${SWC_PROBE_KERNELS})
add_executable(swc_portable_probe ${SWC_PROBE_SOURCES})
target_include_directories(swc_portable_probe PRIVATE ${PROJECT_SOURCE_DIR}/lib/include
                                                      ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
target_link_libraries(swc_portable_probe PRIVATE Eigen3::Eigen Ceres::ceres xsimd Threads::Threads)
# The library's public compile flags (lib/CMakeLists.txt), without its ISA.
target_compile_options(swc_portable_probe PRIVATE -ffp-contract=off)
target_compile_definitions(swc_portable_probe PRIVATE EIGEN_MAX_ALIGN_BYTES=32
                                                      EIGEN_MAX_STATIC_ALIGN_BYTES=32
                                                      SWC_VERSION="${PROJECT_VERSION}")
