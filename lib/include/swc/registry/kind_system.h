// swc/registry/kind_system.h — what the build compiles for a system of a model kind, said once, in
// the kind's registration file (lib/src/registry/kinds/<kind>.cc), one line per system after its
// SWC_REGISTER_KIND:
//
//   SWC_KIND_SYSTEM(FiveLinkSystem, "swc/hybrid/five_link_system.h", BATCH_KERNELS | ORBIT_TOOLS)
//   SWC_KIND_SYSTEM(FiveLinkRigidLegSystem, "swc/hybrid/five_link_rigid_leg_system.h", ORBIT_TOOLS)
//   SWC_KIND_SYSTEM_CHARTS(CompassSystem, "swc/hybrid/compass_charts.h", CompassCanonicalChart,
//                          CompassTouchdownChart)
//
// SWC_KIND_SYSTEM(Sys, header, parts): Sys is a type name in namespace swc (a class or an alias,
// not a template-id), defined by `header`; parts, or-ed:
//   BATCH_KERNELS  the batched integrator's step kernels for AVX2 + FMA (width 4) and AVX-512F
//                  (width 8), each in a translation unit compiled with its instruction set
//                  (<build>/lib/generated/batch_kernel_<sys>_{avx2,avx512}.cc, from
//                  lib/src/registry/batch_kernel_system.cc.in), declared in the generated
//                  swc/kind_kernels.h, which integrate/batch.h includes: integrate_batch on Sys
//                  runs them whenever the CPU does, whatever the caller's -march.
//   ORBIT_TOOLS    return_map_fixed_point, return_map_floquet and return_map_problem on Sys in its
//                  own coordinates, instantiated once (<build>/lib/generated/instances_<sys>.cc,
//                  from lib/src/registry/instances_system.cc.in) and declared extern in the
//                  generated swc/kind_instances.h, which orbits/instances.h includes.
// SWC_KIND_SYSTEM_CHARTS(Sys, header, SquareChart, ProblemChart): the same tools on Sys in charts
// (orbits/chart.h), defined by `header`: the fixed point and the multipliers in SquareChart, the
// continuation problem in ProblemChart; compiled in Sys's instances_<sys>.cc. Sys needs a
// SWC_KIND_SYSTEM line too (its header).
//
// lib/CMakeLists.txt reads these lines (cmake/SwcKindSystems.cmake: they start a line; wrapping
// does not matter; a line it cannot read stops the configuration, naming the file) and generates
// the translation units and the two headers, so that adding a system edits no shared header, source
// list or CMake list. <sys> is Sys in snake case (FiveLinkSwcSystem: five_link_swc_system). In C++
// the lines only check that their parts are spelled right; they compile nothing.
//
// A project of its own (find_package(swc)) does by hand what the lines do:
// SWC_DECLARE_BATCH_KERNELS and SWC_DEFINE_BATCH_KERNEL (integrate/step_block.h),
// SWC_ORBIT_TOOL_INSTANCES and SWC_ORBIT_TOOL_CHART_INSTANCES (orbits/instances.h).
#pragma once

namespace swc::registry::kind_system {

/// The parts of SWC_KIND_SYSTEM (or-ed).
enum Part : unsigned {
  BATCH_KERNELS = 1u,  ///< the step kernels for widths 4 and 8
  ORBIT_TOOLS = 2u,    ///< the orbit tools' instances in the system's own coordinates
};

}  // namespace swc::registry::kind_system

/// What the build compiles for system SYS (see the top of this header); checks PARTS here.
#define SWC_KIND_SYSTEM(SYS, HEADER, PARTS)                                 \
  namespace swc::registry::kind_system {                                    \
  static_assert(sizeof(HEADER) > 1 && (PARTS) != 0 &&                       \
                    ((PARTS) & ~(BATCH_KERNELS | ORBIT_TOOLS)) == 0,        \
                "SWC_KIND_SYSTEM(" #SYS                                     \
                ", header, parts): parts are BATCH_KERNELS | ORBIT_TOOLS"); \
  }

/// The orbit tools on SYS in two charts (see the top of this header).
#define SWC_KIND_SYSTEM_CHARTS(SYS, HEADER, SQUARE_CHART, PROBLEM_CHART)                      \
  namespace swc::registry::kind_system {                                                      \
  static_assert(sizeof(HEADER) > 1, "SWC_KIND_SYSTEM_CHARTS(" #SYS ", header, " #SQUARE_CHART \
                                    ", " #PROBLEM_CHART "): the charts' header");             \
  }
