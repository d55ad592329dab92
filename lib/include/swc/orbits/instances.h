// swc/orbits/instances.h — the orbit tools on the library's own hybrid systems, compiled once.
//
// return_map_fixed_point (orbits/periodic_orbit.h), return_map_floquet (orbits/floquet.h) and
// return_map_problem (orbits/return_map_problem.h) are templates on the system; on a robot with
// many states their Jet instantiations (the return map on ceres::Jet<double, N> through the
// integrator and the event time) take minutes to compile. For the systems that a kind registers
// with ORBIT_TOOLS or SWC_KIND_SYSTEM_CHARTS (registry/kind_system.h, in
// lib/src/registry/kinds/<kind>.cc) they are instantiated once, in the library (the generated
// instances_<system>.cc), and declared extern in the generated swc/kind_instances.h, which this
// header includes: a file that includes this header calls those instances and compiles none of
// the three templates for these systems again. Results are the same as from the templates (the
// same code).
//
// Systems today: CompassSystem, RimlessWheel, FiveLinkSystem, FiveLinkRigidLegSystem,
// FiveLinkSwcSystem, in their own coordinates; and CompassSystem in its canonical chart (the
// fixed point and the multipliers) and its touchdown chart (the continuation problem),
// hybrid/compass_charts.h. Any other system or chart still instantiates the templates where it
// uses them; a project of its own can compile its instances once with the two macros below
// (`extern` in a header, empty in one source file).
//
//   #include "swc/orbits/instances.h"
//   const auto f = orbits::return_map_floquet(FiveLinkSystem(P), x, 0, 1, opt);  // no recompile
#pragma once

#include <array>
#include <string>

// The kinds' systems and charts (generated from their SWC_KIND_SYSTEM lines) and
// SWC_KIND_ORBIT_TOOL_INSTANCES, the instances below for all of them.
#include "swc/kind_instances.h"  // IWYU pragma: export
#include "swc/orbits/floquet.h"
#include "swc/orbits/periodic_orbit.h"
#include "swc/orbits/return_map_problem.h"

/// The three tools' explicit instantiations for Sys; PREFIX is `extern` (declaration, here) or
/// empty (definition, in one translation unit: the library's generated instances_<system>.cc).
#define SWC_ORBIT_TOOL_INSTANCES(PREFIX, Sys)                                                   \
  PREFIX template ::swc::orbits::FixedPointSummary<Sys::kDim>                                   \
  swc::orbits::return_map_fixed_point<Sys, ::swc::orbits::IdentityChart<Sys::kDim>>(            \
      const Sys&, const std::array<double, Sys::kDim>&, int,                                    \
      const ::swc::orbits::FixedPointOptions&, const ::swc::orbits::IdentityChart<Sys::kDim>&); \
  PREFIX template ::swc::orbits::FloquetResult                                                  \
  swc::orbits::return_map_floquet<Sys, ::swc::orbits::IdentityChart<Sys::kDim>>(                \
      const Sys&, const std::array<double, Sys::kDim>&, int, int,                               \
      const ::swc::orbits::FloquetOptions&, const ::swc::orbits::IdentityChart<Sys::kDim>&);    \
  PREFIX template ::swc::orbits::ContinuationProblem                                            \
  swc::orbits::return_map_problem<Sys, ::swc::orbits::IdentityChart<Sys::kDim>>(                \
      const Sys&, const std::string&, int, const std::array<double, Sys::kDim>&,                \
      const ::swc::orbits::ReturnMapProblemOptions&,                                            \
      const ::swc::orbits::IdentityChart<Sys::kDim>&);

/// The tools for Sys in a chart: fixed point and multipliers in SquareChart, the continuation
/// problem in ProblemChart.
#define SWC_ORBIT_TOOL_CHART_INSTANCES(PREFIX, Sys, SquareChart, ProblemChart)                    \
  PREFIX template ::swc::orbits::FixedPointSummary<SquareChart::kDim>                             \
  swc::orbits::return_map_fixed_point<Sys, SquareChart>(                                          \
      const Sys&, const std::array<double, SquareChart::kDim>&, int,                              \
      const ::swc::orbits::FixedPointOptions&, const SquareChart&);                               \
  PREFIX template ::swc::orbits::FloquetResult swc::orbits::return_map_floquet<Sys, SquareChart>( \
      const Sys&, const std::array<double, Sys::kDim>&, int, int,                                 \
      const ::swc::orbits::FloquetOptions&, const SquareChart&);                                  \
  PREFIX template ::swc::orbits::ContinuationProblem                                              \
  swc::orbits::return_map_problem<Sys, ProblemChart>(                                             \
      const Sys&, const std::string&, int, const std::array<double, ProblemChart::kDim>&,         \
      const ::swc::orbits::ReturnMapProblemOptions&, const ProblemChart&);

SWC_KIND_ORBIT_TOOL_INSTANCES(extern)
