// swc/hybrid/hybrid_system.h — what a hybrid system is to swc: the C++20 concepts that every
// integrator and orbit tool requires of the systems it takes.
//
// A hybrid system (one mode; several modes are one mode with a discrete state in x) has
//   static constexpr int kDim          the state dimension N >= 1 (mechanical state, then any
//                                      controller states: integrators, filters, ...);
//   static constexpr int kMaxGuards    G >= 0, the length of the guard array;
//   int num_guards() const             how many of the G guards are live (<= G);
//   const GuardSpec& guard(int i)      name, crossing direction, action (reset or terminal), the
//                                      termination reason of a terminal guard and whether it is a
//                                      constraint (hybrid/guard.h);
//   rhs(t, x) -> std::array<T, N>      the flow dx/dt = f(t, x); t may enter (commands in time);
//   guards(t, x) -> std::array<T, G>   the guard functions; guard i fires where g_i crosses zero in
//                                      guard(i).direction (integrate/event_rules.h, rule 1);
//   admissible(i, t, x) -> bool        whether a crossing of guard i at (t, x) counts (double);
//   reset(i, t, x) -> std::array<T, N> the jump of guard i (reset guards only).
// rhs, guards and reset are templates on the scalar T: double (scalar integrators), ceres::Jet
// (exact derivatives through flows, event times and resets: shooting, Floquet, continuation) and
// swc::Batch<W> for rhs and guards (one trajectory per SIMD lane). Their code branches only on
// values of double parameters, never on T (use swc::select), so every instantiation computes the
// same function.
//
// Concepts (each names one requirement, so a compiler error says which is missing):
//   HybridSystem<S>           the members above, on double;
//   HybridSystemOn<S, T>      and rhs, guards, reset instantiable on T;
//   DifferentiableSystem<S>   HybridSystemOn<S, ceres::Jet<double, kDim>>: what the Jet routes
//                             (shooting, Floquet by Jets and saltation, continuation) need;
//   BatchableSystem<S, B>     rhs and guards on a SIMD batch type B (integrate/batch.h);
//   ReversibleSystem<S>       declares a reversing involution reverse(x) on any T (R∘R = id and
//                             R∘phi_t = phi_{-t}∘R), for symmetric orbits Fix(F∘R);
//   ParametrisedSystem<S>     named real parameters: parameter_names(), parameter(name),
//                             with_parameter(name, value) -> S (a validated copy), for
//                             continuation and sweeps in any parameter;
//   JetParametrisedSystem<S>  and with_parameter_as(name, v) for a ceres::Jet v: the same system
//                             with its parameters on that Jet type (a system of another type,
//                             HybridSystemOn the Jet), so that one Jet run gives the derivatives
//                             in the state and in the parameter (exact G_mu in continuation);
//   ConservativeSystem<S>     may conserve an energy: conserves_energy() says whether this
//                             configuration does (flows and resets), energy(x) on double and Jets,
//                             energy_pair_product() the product lambda_a lambda_b of the two
//                             multipliers left on an energy level (-1 for an anti-symplectic
//                             reset, +1 for a symplectic one); the Floquet analysis then adds the
//                             energy certificate (orbits/floquet.h).
//
//   static_assert(swc::DifferentiableSystem<MyRobot>);
//   template <swc::HybridSystem Sys> void study(const Sys& sys);
#pragma once

#include <ceres/jet.h>

#include <array>
#include <concepts>
#include <string>
#include <vector>

#include "swc/hybrid/guard.h"

namespace swc {

namespace concept_detail {

template <class S>
concept HasDimensions = requires {
  { S::kDim } -> std::convertible_to<int>;
  { S::kMaxGuards } -> std::convertible_to<int>;
}
&&(S::kDim >= 1) && (S::kMaxGuards >= 0);

template <class S>
concept HasGuardSpecs = requires(const S& s, int i) {
  { s.num_guards() } -> std::convertible_to<int>;
  { s.guard(i) } -> std::convertible_to<const GuardSpec&>;
};

template <class S, class T>
concept HasFlowOn = requires(const S& s, const T& t, const std::array<T, S::kDim>& x) {
  { s.rhs(t, x) } -> std::same_as<std::array<T, S::kDim>>;
};

template <class S, class T>
concept HasGuardsOn = requires(const S& s, const T& t, const std::array<T, S::kDim>& x) {
  { s.guards(t, x) } -> std::same_as<std::array<T, S::kMaxGuards>>;
};

template <class S, class T>
concept HasResetsOn = requires(const S& s, int i, const T& t, const std::array<T, S::kDim>& x) {
  { s.reset(i, t, x) } -> std::same_as<std::array<T, S::kDim>>;
};

template <class S>
concept HasAdmissibility = requires(const S& s, int i, double t,
                                    const std::array<double, S::kDim>& x) {
  { s.admissible(i, t, x) } -> std::convertible_to<bool>;
};

}  // namespace concept_detail

/// A hybrid system on double (see the top of this header).
template <class S>
concept HybridSystem = concept_detail::HasDimensions<S> && concept_detail::HasGuardSpecs<S> &&
    concept_detail::HasFlowOn<S, double> && concept_detail::HasGuardsOn<S, double> &&
    concept_detail::HasResetsOn<S, double> && concept_detail::HasAdmissibility<S>;

/// A hybrid system whose flow, guards and resets also run on the scalar T.
template <class S, class T>
concept HybridSystemOn = HybridSystem<S> && concept_detail::HasFlowOn<S, T> &&
    concept_detail::HasGuardsOn<S, T> && concept_detail::HasResetsOn<S, T>;

/// A hybrid system with exact first derivatives (ceres::Jet of the state's size).
template <class S>
concept DifferentiableSystem = HybridSystem<S> && HybridSystemOn<S, ceres::Jet<double, S::kDim>>;

/// A hybrid system whose flow and guards run on the SIMD batch type B.
template <class S, class B>
concept BatchableSystem =
    HybridSystem<S> && concept_detail::HasFlowOn<S, B> && concept_detail::HasGuardsOn<S, B>;

/// A hybrid system that declares a reversing involution R (reverse(x), on double and Jets).
template <class S>
concept ReversibleSystem = DifferentiableSystem<S> &&
    requires(const S& s, const std::array<double, S::kDim>& x,
             const std::array<ceres::Jet<double, S::kDim>, S::kDim>& xj) {
  { s.reverse(x) } -> std::same_as<std::array<double, S::kDim>>;
  { s.reverse(xj) } -> std::same_as<std::array<ceres::Jet<double, S::kDim>, S::kDim>>;
};

/// A hybrid system with named real parameters (continuation, sweeps).
template <class S>
concept ParametrisedSystem = HybridSystem<S> &&
    requires(const S& s, const std::string& name, double v) {
  { s.parameter_names() } -> std::convertible_to<std::vector<std::string>>;
  { s.parameter(name) } -> std::convertible_to<double>;
  { s.with_parameter(name, v) } -> std::same_as<S>;
};

/// The Jet type of an exact parameter derivative: the state's kDim directions and the parameter.
template <class S>
using ParameterJet = ceres::Jet<double, S::kDim + 1>;

/// A parametrised system whose parameters can be Jets (see the top of this header).
template <class S>
concept JetParametrisedSystem = ParametrisedSystem<S> &&
    requires(const S& s, const std::string& name, const ParameterJet<S>& v) {
  { s.with_parameter_as(name, v) } -> HybridSystemOn<ParameterJet<S>>;
};

/// A hybrid system that declares when it conserves an energy (see the top of this header).
template <class S>
concept ConservativeSystem = DifferentiableSystem<S> &&
    requires(const S& s, const std::array<double, S::kDim>& x,
             const std::array<ceres::Jet<double, S::kDim>, S::kDim>& xj) {
  { s.conserves_energy() } -> std::convertible_to<bool>;
  { s.energy(x) } -> std::convertible_to<double>;
  { s.energy(xj) } -> std::same_as<ceres::Jet<double, S::kDim>>;
  { s.energy_pair_product() } -> std::convertible_to<double>;
};

}  // namespace swc
