// bench/harness/bench_count.h — a scalar type that counts its operations, for the "fraction of
// peak" figures of `swc bench`.
//
// Instantiating a system's rhs on Counted gives the exact number of floating-point operations and
// transcendental calls of one rhs evaluation: the physics is a template on the scalar type, so the
// count is that of the code the batched integrator runs (swc::select evaluates both of its
// arguments, as the SIMD select does; comparisons are not counted).
//
//   const OpCounts ops = count_rhs(sys, x);   // sys.rhs(0, x) on Counted
//   double F = ops.flops(), S = ops.trig;
#pragma once

#include <array>
#include <cmath>

namespace swc::cli::bench_count {

struct OpCounts {
  long add = 0;   ///< + and - (unary minus excluded: a sign flip is not arithmetic)
  long mul = 0;   ///< *
  long div = 0;   ///< /
  long trig = 0;  ///< calls of the sin/cos kernel: sin, cos, sincos
  long sqrt = 0;  ///< sqrt
  long flops() const { return add + mul + div + sqrt; }
};
inline OpCounts g_ops;  ///< single-threaded use only (counting runs once, before any timing)

struct Counted {
  double v = 0.0;
  Counted() = default;
  Counted(double x) : v(x) {}  // NOLINT: T(c) constants
  Counted& operator+=(Counted b) { return ++g_ops.add, v += b.v, *this; }
  Counted& operator-=(Counted b) { return ++g_ops.add, v -= b.v, *this; }
  Counted& operator*=(Counted b) { return ++g_ops.mul, v *= b.v, *this; }
  Counted& operator/=(Counted b) { return ++g_ops.div, v /= b.v, *this; }
};
inline Counted operator+(Counted a, Counted b) {
  return a += b;
}
inline Counted operator-(Counted a, Counted b) {
  return a -= b;
}
inline Counted operator*(Counted a, Counted b) {
  return a *= b;
}
inline Counted operator/(Counted a, Counted b) {
  return a /= b;
}
inline Counted operator-(Counted a) {
  return Counted(-a.v);
}
inline bool operator<(Counted a, Counted b) {
  return a.v < b.v;
}
inline bool operator>(Counted a, Counted b) {
  return a.v > b.v;
}
inline bool operator<=(Counted a, Counted b) {
  return a.v <= b.v;
}
inline bool operator>=(Counted a, Counted b) {
  return a.v >= b.v;
}
inline bool operator==(Counted a, Counted b) {
  return a.v == b.v;
}
inline Counted sin(Counted a) {
  return ++g_ops.trig, Counted(std::sin(a.v));
}
inline Counted cos(Counted a) {
  return ++g_ops.trig, Counted(std::cos(a.v));
}
/// One kernel call for both (swc::math::sincos finds it by argument-dependent lookup): counted as
/// one sin/cos, as the physics' sincos is one call of the kernel.
inline void sincos_of(Counted a, Counted& s, Counted& c) {
  ++g_ops.trig;
  s = Counted(std::sin(a.v));
  c = Counted(std::cos(a.v));
}
inline Counted sqrt(Counted a) {
  return ++g_ops.sqrt, Counted(std::sqrt(a.v));
}

/// The operations of one evaluation of sys.rhs(0, x).
template <class Sys, std::size_t N>
OpCounts count_rhs(const Sys& sys, const std::array<double, N>& x) {
  g_ops = {};
  std::array<Counted, N> xc;
  for (std::size_t k = 0; k < N; ++k) xc[k] = Counted(x[k]);
  const auto f = sys.rhs(Counted(0.0), xc);
  (void)f;
  return g_ops;
}

}  // namespace swc::cli::bench_count
