// A ball bouncing on a vibrating table, brought to swc as a hybrid system of its own: its
// period-one orbit, its multipliers and its first period doubling, each against the closed form.
//
// Model. Table height s = A sin(phi), phase phi' = omega; ball height y, velocity v, y'' = -g.
// State x = (y, v, phi) [m, m/s, rad]. Guard "impact": y - A sin(phi), Falling. Reset (the table
// much heavier, restitution e): v+ = (1 + e) A omega cos(phi) - e v-, and phi+ = phi - 2 pi, which
// keeps the phase in one table period so that the period-one orbit is a fixed point of the map.
//
// Closed form (flight time T = 2 pi / omega, a = -A omega^2 sin(phi*), D = g T / (1 + e)):
//   the orbit leaves at phase phi* with cos(phi*) = A_fold / A, A_fold = g T (1 - e) / (2 omega
//   (1 + e)), and hits at x* = (A sin(phi*), -g T / 2, phi*);
//   its multipliers besides the section's 0 solve l^2 - tau l + e^2 = 0,
//   tau = 1 - e + ((1 + e) a + e g) T / D;
//   it loses stability by period doubling (tau = -(1 + e^2)) at
//   A_pd = sqrt(A_fold^2 + (2 g (1 + e^2) / (omega^2 (1 + e)^2))^2).
#include <swc/core/math.h>
#include <swc/hybrid/hybrid_system.h>
#include <swc/orbits/continuation.h>
#include <swc/orbits/floquet.h>
#include <swc/orbits/periodic_orbit.h>
#include <swc/orbits/return_map_problem.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

struct VibratingTable {
  static constexpr int kDim = 3;
  static constexpr int kMaxGuards = 1;
  double g = 9.81, e = 0.5, omega = 2.0 * std::numbers::pi, A = 0.3;
  swc::GuardSpec impact{"impact", swc::Direction::Falling, swc::GuardAction::Reset,
                        swc::Termination::Fell};

  int num_guards() const { return 1; }
  const swc::GuardSpec& guard(int) const { return impact; }
  template <class T>
  std::array<T, 3> rhs(const T&, const std::array<T, 3>& x) const {
    return {x[1], T(-g), T(omega)};
  }
  template <class T>
  std::array<T, 1> guards(const T&, const std::array<T, 3>& x) const {
    return {x[0] - T(A) * swc::math::sin(x[2])};
  }
  bool admissible(int, double, const std::array<double, 3>&) const { return true; }
  template <class T>
  std::array<T, 3> reset(int, const T&, const std::array<T, 3>& x) const {
    const T sdot = T(A * omega) * swc::math::cos(x[2]);
    return {x[0], T(1.0 + e) * sdot - T(e) * x[1], x[2] - T(2.0 * std::numbers::pi)};
  }

  std::vector<std::string> parameter_names() const { return {"A", "e", "omega", "g"}; }
  double parameter(const std::string& n) const {
    VibratingTable c = *this;
    return *slot(c, n);
  }
  VibratingTable with_parameter(const std::string& n, double v) const {
    VibratingTable c = *this;
    *slot(c, n) = v;
    swc::require(c.A > 0 && c.g > 0 && c.omega > 0 && c.e > 0 && c.e < 1, n, v,
                 "A, g, omega > 0 and 0 < e < 1");
    return c;
  }
  static double* slot(VibratingTable& s, const std::string& n) {
    if (n == "A") return &s.A;
    if (n == "e") return &s.e;
    if (n == "omega") return &s.omega;
    if (n == "g") return &s.g;
    throw swc::InvalidArgument("parameter = " + n + " is invalid: expected A, e, omega or g");
  }
};
static_assert(swc::DifferentiableSystem<VibratingTable> && swc::ParametrisedSystem<VibratingTable>);

int failures = 0;
void check(const char* what, std::complex<double> got, std::complex<double> want, double tol) {
  const bool ok = std::abs(got - want) <= tol;
  char g[64], w[64];
  std::snprintf(g, sizeof g, "%.12f%+.12fi", got.real(), got.imag());
  std::snprintf(w, sizeof w, "%.12f%+.12fi", want.real(), want.imag());
  if (got.imag() == 0.0 && want.imag() == 0.0) {
    std::snprintf(g, sizeof g, "%.12f", got.real());
    std::snprintf(w, sizeof w, "%.12f", want.real());
  }
  std::printf("  %-26s %-32s closed form %-32s |diff| %.1e (tol %.0e) %s\n", what, g, w,
              std::abs(got - want), tol, ok ? "ok" : "FAIL");
  failures += ok ? 0 : 1;
}

int main() {
  using namespace swc::orbits;
  const VibratingTable b;
  const double T = 2.0 * std::numbers::pi / b.omega;
  const double A_fold = b.g * T * (1.0 - b.e) / (2.0 * b.omega * (1.0 + b.e));
  const double A_pd = std::hypot(
      A_fold, 2.0 * b.g * (1.0 + b.e * b.e) / (b.omega * b.omega * (1.0 + b.e) * (1.0 + b.e)));
  const double phi = std::acos(A_fold / b.A), a = -b.A * b.omega * b.omega * std::sin(phi);
  const double tau = 1.0 - b.e + ((1.0 + b.e) * a + b.e * b.g) * T * (1.0 + b.e) / (b.g * T);
  const std::complex<double> root = std::sqrt(std::complex<double>(tau * tau / 4 - b.e * b.e));

  std::printf("period-one orbit at A = %.2f (single shooting from a guess 5%% off)\n", b.A);
  const FixedPointSummary<3> s =
      return_map_fixed_point(b, {1.05 * b.A * std::sin(phi), -0.5 * b.g * T, 1.05 * phi}, 0, {});
  std::printf("  status %s, |P(x) - x| %.1e, %d iterations\n", swc::orbits::to_string(s.status),
              s.residual, s.iterations);
  failures += s.converged() ? 0 : 1;
  check("impact phase phi* [rad]", s.x[2], phi, 1e-10);
  check("impact velocity v- [m/s]", s.x[1], -0.5 * b.g * T, 1e-10);
  check("period [s]", s.period, T, 1e-10);

  std::printf("multipliers (saltation and Jet routes; the section's 0 left out)\n");
  for (FloquetMethod m : {FloquetMethod::Saltation, FloquetMethod::Jet}) {
    FloquetOptions fo;
    fo.method = m;
    const FloquetResult f = return_map_floquet(b, s.x, 0, 1, fo);
    failures += f.ok ? 0 : 1;
    if (!f.ok) continue;
    std::vector<std::complex<double>> l;
    for (int i = 0; i < 3; ++i)
      if (i != f.trivial_index) l.push_back(f.multipliers[i]);
    const std::complex<double> l1 = tau / 2 + root, l2 = tau / 2 - root;
    const int j = std::abs(l[0] - l1) < std::abs(l[1] - l1) ? 0 : 1;
    std::printf("  %s route, class %s\n", to_string(m), to_string(f.classification));
    check("lambda_1", l[j], l1, 1e-10);
    check("lambda_2", l[1 - j], l2, 1e-10);
    check("section multiplier", std::abs(f.multipliers[f.trivial_index]), 0.0, 1e-10);
  }

  std::printf("continuation in A from %.2f to 0.45\n", b.A);
  const ContinuationProblem p = return_map_problem(b, "A", 0, s.x, {});
  ContinuationOptions co;
  co.mu_min = 0.2;
  co.mu_max = 0.45;
  co.ds_initial = 0.01;
  co.ds_max = 0.03;
  const ContinuationResult r =
      continue_branch(p, Eigen::Map<const Eigen::Vector3d>(s.x.data()), b.A, co);
  double worst = 0.0;
  for (const auto& q : r.points)
    if (q.converged()) worst = std::max(worst, std::abs(std::cos(q.x[2]) - A_fold / q.mu));
  std::printf("  %zu points, status %s\n", r.points.size(), to_string(r.status));
  check("max |cos phi* - A_fold/A|", worst, 0.0, 1e-10);
  const SpecialPoint* pd = nullptr;
  for (const auto& sp : r.special)
    if (sp.type == PointType::PeriodDoubling) pd = &sp;
  failures += pd != nullptr && r.special.size() == 1 ? 0 : 1;
  if (pd != nullptr) {
    check("period doubling A_pd [m]", pd->point.mu, A_pd, 1e-9);
    check("crossing multiplier", pd->crossing.at(0), -1.0, 1e-8);
  }
  std::printf("%s\n",
              failures == 0 ? "all figures agree with the closed forms" : "SOME FIGURES DISAGREE");
  return failures == 0 ? 0 : 1;
}
