cmake_minimum_required(VERSION 3.25)
project(swc VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Numerical analysis of hybrid periodic orbits of walking robots")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(BUILD_TESTING "Build the tests" ON)
option(SWC_BUILD_APPS "Build the swc command line" ON)
option(SWC_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(SWC_BUILD_EXAMPLES "Build the bring-your-own-model examples (examples/)" ON)
option(SWC_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
option(SWC_MPI "Distribute batch, region, sweep, fix-surface and verify over MPI ranks (mpirun)" ON)

include(GNUInstallDirs)

# Rebuilds go through ccache when it is installed (scripts/setup installs it) and the user did not
# choose another launcher: a header change recompiles most of swc, and the cache makes the rebuild
# that follows a revert or a branch switch nearly free.
option(SWC_PCH "Precompile the third-party headers (Eigen, Ceres' Jet, CLI11, GoogleTest, ...)" ON)
find_program(SWC_CCACHE ccache)
set(SWC_CCACHE_LAUNCHER "")
if(SWC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(SWC_CCACHE_LAUNCHER ${SWC_CCACHE})
elseif(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "(^|/)ccache$")  # -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
  set(SWC_CCACHE_LAUNCHER ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
if(SWC_CCACHE_LAUNCHER AND SWC_PCH)
  # ccache caches a file compiled with a precompiled header only under this sloppiness (the
  # header's own contents are still hashed: the ccache manual, "Precompiled headers"); without it
  # every such compile is "uncacheable". ccache 4.7 takes no settings on its command line.
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${SWC_CCACHE_LAUNCHER})
elseif(SWC_CCACHE_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SWC_CCACHE_LAUNCHER})
endif()
# Precompiled headers: every file of the library, the command line and the unit tests parses the
# same third-party headers (about 4 s a file: Eigen, Ceres' Jet, CLI11, nlohmann-json, fmt,
# GoogleTest), and a cold build, which CI runs, has some 160 files. Each of those targets
# precompiles its list once (swc_precompile_headers); files compiled with other flags (the per-ISA
# kernels, the MPI transport, the bench's scalar peak) skip it. The headers of swc itself stay out
# of the lists, so a file that forgets an include of ours still fails to build. -DSWC_PCH=OFF
# builds without.
function(swc_precompile_headers target)
  if(SWC_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
set(SWC_PCH_STD <algorithm> <array> <cmath> <functional> <limits> <memory> <optional> <string>
    <vector> <Eigen/Dense> <ceres/jet.h>)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(SUNDIALS 6 REQUIRED)
find_package(NLopt REQUIRED)
find_package(xtl REQUIRED)  # Debian's xsimd target links the xtl target by name
find_package(xsimd REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# MPI (Open MPI from Debian: openmpi-bin, libopenmpi-dev; scripts/setup installs them) is on when
# CMake finds it; -DSWC_MPI=OFF builds without it (swc then refuses to run under mpirun with more
# than one process).
set(SWC_WITH_MPI OFF)
if(SWC_MPI)
  set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only, from C++
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(SWC_WITH_MPI ON)
  else()
    message(WARNING "SWC_MPI: no MPI found (install openmpi-bin libopenmpi-dev); building without")
  endif()
endif()
find_program(SWC_MPIRUN NAMES mpirun mpiexec)
message(STATUS "swc: MPI transport ${SWC_WITH_MPI}")

# Warnings of swc's own targets (SWC_WARNINGS, used by lib/, apps/, tests/, bench/): -Wall -Wextra,
# and with -DSWC_WERROR=ON (what scripts/test, and so CI, configures) every warning is an error.
# The third-party headers are system headers (imported targets), so their own code is not
# diagnosed, with one exception that no include flag reaches: GCC 12's AVX-512 intrinsics
# (avx512fintrin.h, avx512dqintrin.h) initialise their placeholders from themselves
# (`__m512d __Y = __Y;` in _mm512_undefined_pd), and every inlined use of them in Eigen's and
# xsimd's AVX-512 code reports -Wmaybe-uninitialized at the intrinsic (GCC bug 105593, fixed in
# GCC 13; a #pragma GCC diagnostic around the include does not survive a precompiled header).
# So with GCC < 13 that one warning is off where AVX-512 code is compiled: every file when
# -march=native enables AVX-512, else only the AVX-512 kernels (SWC_AVX512_KERNEL_FLAGS). On an
# AVX2 machine, with GCC >= 13 or with clang it stays on for all of swc's code.
option(SWC_WERROR "Treat warnings in swc's own targets as errors" OFF)
set(SWC_WARNINGS -Wall -Wextra)
if(SWC_WERROR)
  list(APPEND SWC_WARNINGS -Werror)
endif()
set(SWC_GCC_AVX512_BUG OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(SWC_GCC_AVX512_BUG ON)
endif()
set(SWC_AVX512_KERNEL_FLAGS -mavx512f -mavx2 -mfma)
if(SWC_GCC_AVX512_BUG)
  list(APPEND SWC_AVX512_KERNEL_FLAGS -Wno-uninitialized -Wno-maybe-uninitialized)
  if(SWC_NATIVE)
    include(CheckCXXSourceCompiles)
    set(CMAKE_REQUIRED_FLAGS -march=native)
    check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() {}"
                              SWC_NATIVE_HAS_AVX512)
    unset(CMAKE_REQUIRED_FLAGS)
    if(SWC_NATIVE_HAS_AVX512)
      list(APPEND SWC_WARNINGS -Wno-maybe-uninitialized -Wno-uninitialized)
    endif()
  endif()
  # GCC 12's -Warray-bounds also misreads Eigen's packet loads of small dynamic-size maps as reads
  # past the end (inside avxintrin.h or avx512fintrin.h, whatever the -march: seen with
  # -march=znver1 and with native AVX-512): off for GCC < 13.
  list(APPEND SWC_WARNINGS -Wno-array-bounds)
endif()

# ISA flags are a property of this build tree, not of the swc::swc target: every target built here
# (library, command line, tests, benchmarks, in-tree examples) is compiled for this machine, while
# a project that links an installed swc::swc keeps its own -march. The library resolves the batch
# width per translation unit and asks the CPU at run time (core/simd.h), so mixed flags are safe.
# The portable probe (tests/portable/) is declared before -march=native, so that it is compiled
# for the baseline whatever SWC_NATIVE says.
if(BUILD_TESTING)
  add_subdirectory(tests/portable)
endif()
if(SWC_NATIVE)
  add_compile_options(-march=native)
endif()

add_subdirectory(lib)
if(SWC_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SWC_BUILD_EXAMPLES)
  add_subdirectory(examples/vibrating_table)
endif()
if(SWC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

# Install rule and package config: another project can find_package(swc) and link swc::swc.
include(CMakePackageConfigHelpers)
install(DIRECTORY lib/include/swc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS swc EXPORT swcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT swcTargets NAMESPACE swc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swc)
configure_package_config_file(cmake/swcConfig.cmake.in ${CMAKE_BINARY_DIR}/swcConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swc)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/swcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/swcConfig.cmake ${CMAKE_BINARY_DIR}/swcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swc)
