// swc/core/scalar.h — what the physics needs to know about its scalar type.
//
// The models, controllers, guards and resets of swc are written once, as templates on a scalar
// type T. Three families of T are supported:
//   * double                       the scalar integrators;
//   * ceres::Jet<double, N>        exact first derivatives (shooting, monodromy, continuation);
//   * xsimd::batch<double, A>      one trajectory per SIMD lane (the batched integrator).
// Physics code calls sin/cos/sqrt unqualified after `using std::sin;` etc., so that argument-
// dependent lookup picks ceres:: or xsimd:: overloads. Constants are written T(c). Branches that
// depend on the state are written with swc::select so that they vectorise.
//
// Traits provided here:
//   value_of(x)      the double value (lane 0 for batches is NOT provided: batches have no value)
//   select(c, a, b)  c ? a : b, elementwise for batches
//   is_jet_v<T>      true for ceres::Jet
#pragma once

#include <ceres/jet.h>

#include <cmath>
#include <type_traits>

namespace swc {

template <class T>
struct is_jet : std::false_type {};
template <class S, int N>
struct is_jet<ceres::Jet<S, N>> : std::true_type {};
template <class T>
inline constexpr bool is_jet_v = is_jet<T>::value;

/// The double value of a scalar (the real part of a Jet).
inline double value_of(double x) {
  return x;
}
template <class S, int N>
double value_of(const ceres::Jet<S, N>& x) {
  return value_of(x.a);
}

/// A model parameter of scalar type S as the computation's scalar T: the parameter itself when T
/// is S (a Jet parameter in a Jet run of the same type carries its derivative), its value when S
/// is a Jet and T is not (double evaluations and one-direction rate Jets decide on values), else
/// T(p) (double parameters in any computation, SIMD batches included).
template <class T, class S>
T param_cast(const S& p) {
  if constexpr (std::is_same_v<T, S>)
    return p;
  else if constexpr (is_jet_v<S>)
    return T(value_of(p));
  else
    return T(p);
}

/// c ? a : b. For double and Jet the condition is a bool; batch overloads live in
/// swc/core/simd.h, where xsimd::select is used with a batch_bool condition.
template <class T>
T select(bool c, const T& a, const T& b) {
  return c ? a : b;
}

/// x * x, written once.
template <class T>
T square(const T& x) {
  return x * x;
}

}  // namespace swc
