# The swc library: public headers in include/swc/<layer>/, sources in src/<layer>/.
file(GLOB_RECURSE SWC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
# The MPI transport (run/mpi_transport.h): the real one with MPI, else the stub that says so.
list(FILTER SWC_SOURCES EXCLUDE REGEX "/src/run/mpi_transport(_none)?\\.cc$")
if(SWC_WITH_MPI)
  list(APPEND SWC_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/run/mpi_transport.cc)
else()
  list(APPEND SWC_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/run/mpi_transport_none.cc)
endif()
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
target_compile_options(swc PRIVATE ${SWC_WARNINGS} -Wpedantic)
# MPI's headers and flags for its one translation unit only (the others keep their flags and
# their ccache entries); its libraries for whatever links swc.
if(SWC_WITH_MPI)
  get_target_property(SWC_MPI_INCLUDES MPI::MPI_CXX INTERFACE_INCLUDE_DIRECTORIES)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/run/mpi_transport.cc PROPERTIES
                              INCLUDE_DIRECTORIES "${SWC_MPI_INCLUDES}")
  target_link_libraries(swc PRIVATE $<LINK_ONLY:MPI::MPI_CXX>)
endif()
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
swc_precompile_headers(swc ${SWC_PCH_STD} <fmt/format.h> <nlohmann/json.hpp>)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/run/mpi_transport.cc PROPERTIES
                            SKIP_PRECOMPILE_HEADERS ON)
# What the build compiles for the systems of the model kinds: each file of src/registry/kinds/ ends
# with one SWC_KIND_SYSTEM line per system (registry/kind_system.h), read here
# (cmake/SwcKindSystems.cmake), so that a kind's system adds a line to its registration and edits
# no shared header, source list or CMake list. For a system registered with
#   BATCH_KERNELS  the batched integrator's step kernels (integrate/batch_kernel.h): one translation
#                  unit per instruction set, generated/batch_kernel_<system>_{avx2,avx512}.cc,
#                  compiled for that instruction set whatever SWC_NATIVE says and called only when
#                  the CPU runs it (integrate/batch.h); declared in swc/kind_kernels.h, which
#                  integrate/batch.h includes. A portable build thus runs the same SIMD kernels as a
#                  native one; every symbol they define carries its instruction set in its name
#                  (tests/integrate/batch_kernel_symbols_test.sh), so none can stand in for baseline
#                  code.
#   ORBIT_TOOLS    the orbit tools' explicit instances (orbits/instances.h),
#                  generated/instances_<system>.cc, declared extern in swc/kind_instances.h, which
#                  orbits/instances.h includes; a SWC_KIND_SYSTEM_CHARTS line adds the tools in two
#                  charts of the system to the same translation unit.
# The two headers are generated into generated/include/swc/ and installed with the others.
include(${PROJECT_SOURCE_DIR}/cmake/SwcKindSystems.cmake)
file(GLOB SWC_KIND_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/registry/kinds/*.cc)
swc_scan_kind_systems(${SWC_KIND_FILES})
set(SWC_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
swc_kind_headers(${SWC_GENERATED_INCLUDE})
swc_kind_kernel_sources(SWC_KIND_KERNELS ${CMAKE_CURRENT_BINARY_DIR}/generated)
swc_kind_instance_sources(SWC_KIND_INSTANCES ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_sources(swc PRIVATE ${SWC_KIND_KERNELS} ${SWC_KIND_INSTANCES})
target_include_directories(swc PUBLIC $<BUILD_INTERFACE:${SWC_GENERATED_INCLUDE}>)
install(FILES ${SWC_GENERATED_INCLUDE}/swc/kind_kernels.h
              ${SWC_GENERATED_INCLUDE}/swc/kind_instances.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/swc)
# The orbit tools of trees (registry/tree_ops.h): one translation unit per joint count, so that
# the instantiations (about a minute each) build in parallel and a change recompiles one size.
# SWC_MAX_TREE_JOINTS must equal kMaxTreeJoints (models/tree_robot.h).
set(SWC_MAX_TREE_JOINTS 12)
foreach(SWC_TREE_N RANGE 1 ${SWC_MAX_TREE_JOINTS})
  set(SWC_TREE_OPS_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/tree_ops_${SWC_TREE_N}.cc)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/registry/tree_ops_n.cc.in ${SWC_TREE_OPS_SOURCE}
                 @ONLY)
  target_sources(swc PRIVATE ${SWC_TREE_OPS_SOURCE})
  # Without the loop auto-vectoriser: 13 % less compile time per joint count (46 -> 40 s for 6
  # joints, GCC 12), the same numbers (GCC vectorises no floating-point reduction without
  # -fassociative-math, so every result is bit for bit that of the vectorised code; Eigen's and
  # ceres::Jet's own SIMD code is unaffected).
  set_source_files_properties(${SWC_TREE_OPS_SOURCE} PROPERTIES INCLUDE_DIRECTORIES
                              ${CMAKE_CURRENT_SOURCE_DIR}/src/registry COMPILE_OPTIONS
                              -fno-tree-vectorize)
  # The batched runs (registry/tree_batch.h) and their step kernels for AVX2 and AVX-512.
  set(SWC_TREE_BATCH_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/tree_batch_${SWC_TREE_N}.cc)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/registry/tree_batch_n.cc.in
                 ${SWC_TREE_BATCH_SOURCE} @ONLY)
  target_sources(swc PRIVATE ${SWC_TREE_BATCH_SOURCE})
  foreach(SWC_TREE_ISA IsaAvx2 IsaAvx512)
    if(SWC_TREE_ISA STREQUAL "IsaAvx2")
      set(SWC_TREE_W 4)
      set(SWC_TREE_SUFFIX avx2)
      set(SWC_TREE_FLAGS -mavx2 -mfma)
    else()
      set(SWC_TREE_W 8)
      set(SWC_TREE_SUFFIX avx512)
      set(SWC_TREE_FLAGS ${SWC_AVX512_KERNEL_FLAGS})
    endif()
    set(SWC_TREE_KERNEL
        ${CMAKE_CURRENT_BINARY_DIR}/generated/batch_kernel_tree_${SWC_TREE_N}_${SWC_TREE_SUFFIX}.cc)
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/registry/batch_kernel_tree_n.cc.in
                   ${SWC_TREE_KERNEL} @ONLY)
    target_sources(swc PRIVATE ${SWC_TREE_KERNEL})
    set_source_files_properties(${SWC_TREE_KERNEL} PROPERTIES SKIP_PRECOMPILE_HEADERS ON
                                COMPILE_OPTIONS "${SWC_TREE_FLAGS}")
  endforeach()
endforeach()
# The model registry (registry/registry.h): every file of src/registry/kinds/ registers one kind
# (SWC_REGISTER_KIND); registry.cc collects them through this generated list, so that adding a kind
# adds a file and edits nothing shared.
set(SWC_KIND_LIST "// Generated by lib/CMakeLists.txt from src/registry/kinds/*.cc.\n")
foreach(SWC_KIND_FILE ${SWC_KIND_FILES})
  get_filename_component(SWC_KIND_ID ${SWC_KIND_FILE} NAME_WE)
  string(APPEND SWC_KIND_LIST "SWC_KIND(${SWC_KIND_ID})\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/swc_registry_kinds.inc
     CONTENT "${SWC_KIND_LIST}")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/registry/registry.cc PROPERTIES
                            INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/registry/tree_ops.cc PROPERTIES
                            COMPILE_DEFINITIONS SWC_MAX_TREE_JOINTS=${SWC_MAX_TREE_JOINTS})
