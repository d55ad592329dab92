// The five-link robot (models/five_link.h, five_link_impact.h) against an independent SymPy
// derivation (tests/models/five_link_oracle.py, run by CTest as models.five_link_oracle.generate),
// against the compass (models/compass.h, compass_impact.h) in the reduced case, and against the
// laws of mechanics (energy, angular momentum, dissipation) on its own.
//
// Scale of a comparison: max_i |got_i - want_i| / max(1, max_i |want_i|) over the entries of the
// vector or matrix (the max-norm of the difference over the max-norm of the oracle's value, floored
// at 1 in the quantity's SI unit).
#include "swc/models/five_link.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "common/bitwise.h"
#include "common/simd_widths.h"
#include "swc/core/error.h"
#include "swc/core/simd.h"
#include "swc/integrate/dop853.h"
#include "swc/models/compass.h"
#include "swc/models/compass_impact.h"
#include "swc/models/five_link_impact.h"

namespace swc {
namespace {

using five_link::Input4;
using five_link::State10;
using five_link::Vec5;

double scaled_error(const std::vector<double>& got, const std::vector<double>& want) {
  EXPECT_EQ(got.size(), want.size());
  double d = 0.0, s = 1.0;
  for (std::size_t i = 0; i < want.size() && i < got.size(); ++i) {
    d = std::max(d, std::abs(got[i] - want[i]));
    s = std::max(s, std::abs(want[i]));
  }
  return d / s;
}

template <std::size_t N>
std::vector<double> vec(const std::array<double, N>& a) {
  return {a.begin(), a.end()};
}
template <std::size_t R, std::size_t C>
std::vector<double> vec(const std::array<std::array<double, C>, R>& A) {
  std::vector<double> v;
  for (const auto& row : A) v.insert(v.end(), row.begin(), row.end());
  return v;
}
std::vector<double> vec(const nlohmann::json& j) {
  std::vector<double> v;
  if (j.is_number()) return {j.get<double>()};
  for (const auto& e : j) {
    if (e.is_array())
      for (const auto& x : e) v.push_back(x.get<double>());
    else
      v.push_back(e.get<double>());
  }
  return v;
}

// ------------------------------------------------------------------ the independent derivation

TEST(FiveLinkOracle, EveryQuantityAtEveryCaseTo1e12) {
  const char* path = std::getenv("SWC_FIVE_LINK_ORACLE");
  if (!path)
    GTEST_SKIP() << "needs the oracle's JSON: run through CTest (models.five_link_oracle.compare), "
                    "which sets SWC_FIVE_LINK_ORACLE";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open the oracle's output " << path;
  const auto doc = nlohmann::json::parse(in);
  const auto& cases = doc.at("cases");
  ASSERT_GE(cases.size(), 24u);
  double worst = 0.0;
  std::string worst_what;
  int k = 0;
  for (const auto& c : cases) {
    FiveLinkParams P;
    for (const auto& [name, value] : c.at("params").items())
      set_five_link_parameter(P, name, value.get<double>());
    const FiveLinkModel R(P);
    Vec5<double> q, qd;
    Input4<double> u;
    for (int i = 0; i < 5; ++i) q[i] = c.at("q")[i].get<double>();
    for (int i = 0; i < 5; ++i) qd[i] = c.at("qd")[i].get<double>();
    for (int i = 0; i < 4; ++i) u[i] = c.at("u")[i].get<double>();
    const State10<double> x{q[0], q[1], q[2], q[3], q[4], qd[0], qd[1], qd[2], qd[3], qd[4]};
    const auto imp = five_link::impact(R, x);
    const auto g = five_link::ground_reaction(R, q, qd, u);
    const auto& ci = c.at("impact");
    const std::vector<std::pair<std::string, std::pair<std::vector<double>, std::vector<double>>>>
        checks = {
            {"M", {vec(five_link::mass_matrix(R, q)), vec(c.at("M"))}},
            {"h", {vec(five_link::bias_forces(R, q, qd)), vec(c.at("h"))}},
            {"Q_spring", {vec(five_link::spring_forces(R, q, qd)), vec(c.at("Q_spring"))}},
            {"Q_u", {vec(five_link::input_forces(u)), vec(c.at("Q_u"))}},
            {"qdd", {vec(five_link::accelerations(R, q, qd, u)), vec(c.at("qdd"))}},
            {"T", {{five_link::kinetic_energy(R, q, qd)}, vec(c.at("T"))}},
            {"V_gravity", {{five_link::gravity_potential(R, q)}, vec(c.at("V_gravity"))}},
            {"V_spring", {{five_link::spring_potential(R, q)}, vec(c.at("V_spring"))}},
            {"com", {vec(five_link::center_of_mass(R, q)), vec(c.at("com"))}},
            {"com_velocity", {vec(five_link::com_velocity(R, q, qd)), vec(c.at("com_velocity"))}},
            {"fn", {{g.normal}, vec(c.at("fn"))}},
            {"ft", {{g.tangent}, vec(c.at("ft"))}},
            {"swing_foot_height",
             {{five_link::swing_foot_height(R, q)}, vec(c.at("swing_foot_height"))}},
            {"hip_height", {{five_link::hip_height(R, q)}, vec(c.at("hip_height"))}},
            {"torso_com_height",
             {{five_link::torso_com_height(R, q)}, vec(c.at("torso_com_height"))}},
            {"impact.qd_plus", {vec(imp.qd_plus), vec(ci.at("qd_plus"))}},
            {"impact.foot_velocity_plus",
             {vec(imp.trailing_foot_velocity), vec(ci.at("foot_velocity_plus"))}},
            {"impact.foot_impulse",
             {{imp.foot_impulse.normal, imp.foot_impulse.tangent}, vec(ci.at("foot_impulse"))}},
            {"impact.lock_impulse", {vec(imp.lock_impulse), vec(ci.at("lock_impulse"))}},
            {"impact.kinetic_energy_loss",
             {{imp.kinetic_energy_loss},
              {ci.at("T_minus").get<double>() - ci.at("T_plus").get<double>()}}},
            {"impact.x_plus_relabelled", {vec(imp.x_plus), vec(ci.at("x_plus_relabelled"))}},
        };
    for (const auto& [what, gw] : checks) {
      const double e = scaled_error(gw.first, gw.second);
      EXPECT_LE(e, 1e-12) << "case " << k << ": " << what;
      if (e > worst) {
        worst = e;
        worst_what = "case " + std::to_string(k) + " " + what;
      }
    }
    ++k;
  }
  std::printf("five-link vs SymPy oracle: %d cases, worst scaled error %.3g (%s)\n", k, worst,
              worst_what.c_str());
}

// --------------------------------------------------------------------------- random states

struct RandomStates {
  std::mt19937 rng{20261217};
  std::uniform_real_distribution<double> ang{-0.6, 0.6}, len{0.3, 0.45}, rate{-2.0, 2.0},
      inp{-5.0, 5.0};
  State10<double> state() {
    return {ang(rng),  ang(rng),  len(rng),  len(rng),  ang(rng),
            rate(rng), rate(rng), rate(rng), rate(rng), rate(rng)};
  }
  Input4<double> input() { return {inp(rng), inp(rng), inp(rng), inp(rng)}; }
};

FiveLinkParams sloped_params() {
  FiveLinkParams P;
  P.slope = 0.05;
  P.c_l = 5.0;
  return P;
}

// ------------------------------------------------------------------------------ mechanics

TEST(FiveLink, EnergyConservedOnPassiveSpringFlowOverOneSecond) {
  // c_l = 0, u = 0, no impact: E = T + V_g + V_s is a first integral. DOP853's 8th-order step at a
  // fixed h = 1/4000 s (about 1/350 of the fastest spring period, 2 pi sqrt(m_l / k_l) = 0.089 s).
  const FiveLinkModel R(FiveLinkParams{});
  const Input4<double> u{0.0, 0.0, 0.0, 0.0};
  State10<double> x{0.05, -0.1, 0.39, 0.41, 0.02, 0.4, -0.6, 0.3, -0.2, 0.1};
  auto f = [&](double, const State10<double>& y) { return five_link::flow(R, y, u); };
  const double E0 = five_link::energy(R, x);
  const double scale = value_of(R.params.total_mass()) * R.params.g * R.params.r0;  // 23.5 J
  dop853::Workspace<double, 10> w;
  const int steps = 4000;
  const double h = 1.0 / steps;
  double worst = 0.0;
  for (int n = 0; n < steps; ++n) {
    w.k[0] = f(n * h, x);
    dop853::trial_step(f, n * h, h, x, w);
    x = w.y1;
    worst = std::max(worst, std::abs(five_link::energy(R, x) - E0));
  }
  EXPECT_LE(worst / scale, 1e-10) << "E0 = " << E0 << " J";
  // The motion did exercise every coordinate (the legs bounced on their springs).
  EXPECT_GT(std::abs(x[0] - 0.05), 0.1);
  std::printf("five-link passive flow: |E - E0| <= %.3g J over 1 s (%.3g of m g r0)\n", worst,
              worst / scale);
}

TEST(FiveLink, ImpactConservesAngularMomentumAboutTheStrikingFootAndStopsIt) {
  RandomStates rs;
  for (const FiveLinkParams& P : {FiveLinkParams{}, sloped_params()}) {
    const FiveLinkModel R(P);
    for (int k = 0; k < 50; ++k) {
      const State10<double> xm = rs.state();
      const auto q = five_link::positions(xm), qd = five_link::rates(xm);
      const auto imp = five_link::impact(R, xm);
      const auto psw = five_link::swing_foot_position(R, q);
      // Before: the pinned robot (stance foot at rest at the origin), about p_sw.
      const double Lm = five_link::angular_momentum_about(R, q, qd, psw);
      // After, on the extended tree with the old stance foot moving, about the same point.
      multibody::Vector<double, 7> e, ed;
      const auto th = multibody::Vector<double, 5>{q[0], q[2], q[4] - q[0], q[1] - q[0], q[3]};
      const auto thd = multibody::Vector<double, 5>{
          imp.qd_plus[0], imp.qd_plus[2], imp.qd_plus[4] - imp.qd_plus[0],
          imp.qd_plus[1] - imp.qd_plus[0], imp.qd_plus[3]};
      e = {0.0, 0.0, th[0], th[1], th[2], th[3], th[4]};
      ed = {imp.trailing_foot_velocity[0],
            imp.trailing_foot_velocity[1],
            thd[0],
            thd[1],
            thd[2],
            thd[3],
            thd[4]};
      const double Lp_ext = multibody::angular_momentum_about(
                                R.extended, e, ed, multibody::Vec3<double>{psw[0], psw[1], 0.0})
                                .z;
      // After, relabelled: the new pinned robot about its own stance foot (the same point).
      const double Lp = five_link::angular_momentum_about(R, five_link::positions(imp.x_plus),
                                                          five_link::rates(imp.x_plus), {0.0, 0.0});
      const double sL = std::max(1.0, std::abs(Lm));
      EXPECT_LE(std::abs(Lp_ext - Lm) / sL, 1e-12) << "case " << k;
      EXPECT_LE(std::abs(Lp - Lm) / sL, 1e-12) << "case " << k;
      // The striking foot stops and the legs are locked.
      const auto vsw = multibody::point_velocity(
          R.extended,
          [&] {
            multibody::Data<double, 7> d;
            multibody::forward_kinematics(R.extended, e, ed, d);
            return d;
          }(),
          2 + five_link::kSwingShank, multibody::zero_vec3<double>());
      const double sv = std::max(1.0, std::abs(qd[0]) + std::abs(qd[1]));
      EXPECT_LE(std::abs(vsw.x) / sv, 1e-12);
      EXPECT_LE(std::abs(vsw.y) / sv, 1e-12);
      EXPECT_LE(std::abs(imp.qd_plus[2]), 1e-12 * sv);
      EXPECT_LE(std::abs(imp.qd_plus[3]), 1e-12 * sv);
      // Relabelled: the new swing foot (old stance foot) moves with the trailing-foot velocity
      // the extended solution gives it, and sits where the old stance foot was.
      const auto xp = imp.x_plus;
      const auto qp = five_link::positions(xp), qdp = five_link::rates(xp);
      const auto Jsw = multibody::point_jacobian(
          R.pinned, multibody::Vector<double, 5>{qp[0], qp[2], qp[4] - qp[0], qp[1] - qp[0], qp[3]},
          five_link::kSwingShank, multibody::zero_vec3<double>());
      const multibody::Vector<double, 5> thdp{qdp[0], qdp[2], qdp[4] - qdp[0], qdp[1] - qdp[0],
                                              qdp[3]};
      const double vx = multibody::dot(Jsw[0], thdp), vy = multibody::dot(Jsw[1], thdp);
      EXPECT_LE(std::abs(vx - imp.trailing_foot_velocity[0]) / sv, 1e-12);
      EXPECT_LE(std::abs(vy - imp.trailing_foot_velocity[1]) / sv, 1e-12);
      const auto pnew = five_link::swing_foot_position(R, qp);
      EXPECT_LE(std::abs(pnew[0] + psw[0]), 1e-15);
      EXPECT_LE(std::abs(pnew[1] + psw[1]), 1e-15);
    }
  }
}

TEST(FiveLink, KineticEnergyNeverRisesAtAnImpact) {
  RandomStates rs;
  double least = 1e300;
  for (const FiveLinkParams& P : {FiveLinkParams{}, sloped_params()}) {
    const FiveLinkModel R(P);
    for (int k = 0; k < 500; ++k) {
      const State10<double> xm = rs.state();
      const auto imp = five_link::impact(R, xm);
      const double Tm =
          five_link::kinetic_energy(R, five_link::positions(xm), five_link::rates(xm));
      const double Tp = five_link::kinetic_energy(R, five_link::positions(imp.x_plus),
                                                  five_link::rates(imp.x_plus));
      EXPECT_LE(Tp, Tm + 1e-13 * std::max(1.0, Tm)) << "case " << k;
      EXPECT_GE(imp.kinetic_energy_loss, 0.0);
      EXPECT_NEAR(imp.kinetic_energy_loss, Tm - Tp, 1e-12 * std::max(1.0, Tm));
      least = std::min(least, Tm - Tp);
    }
  }
  EXPECT_GT(least, -1e-12);
}

TEST(FiveLink, MassMatrixIsSymmetricPositiveDefiniteAndEqualsTwiceTheKineticEnergy) {
  RandomStates rs;
  const FiveLinkModel R(sloped_params());
  for (int k = 0; k < 50; ++k) {
    const auto x = rs.state();
    const auto q = five_link::positions(x), qd = five_link::rates(x);
    const auto M = five_link::mass_matrix(R, q);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) EXPECT_EQ(M[i][j], M[j][i]);
    const double Tq = 0.5 * multibody::dot(qd, multibody::matvec(M, qd));
    EXPECT_NEAR(Tq, five_link::kinetic_energy(R, q, qd), 1e-13 * std::max(1.0, Tq));
    auto F = M;
    multibody::ldlt_factor(F);
    for (int i = 0; i < 5; ++i) EXPECT_GT(F[i][i], 0.0);
  }
}

// ----------------------------------------------------------------------- reduction to the compass

TEST(FiveLink, ReducesToTheCompassWithLegsHeldAtR0) {
  for (const double slope : {0.0, 0.05}) {
    CompassParams C;  // m1 = 2, m2 = 1.2, L = 0.4, b = 0.2
    C.slope = slope;
    FiveLinkParams P;
    P.m_u = 0.0;
    P.I_u = 0.0;
    P.I_l = 0.0;
    P.c = 0.0;
    P.m_t = 0.0;
    P.I_t = 0.04;  // a massless torso that turns freely about the hip
    P.m_h = C.m1;
    P.m_l = C.m2;
    P.d_l = C.L - C.b;
    P.r0 = C.L;
    P.g = C.g;
    P.slope = slope;
    const FiveLinkModel R(P);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ang(-0.6, 0.6), rate(-2.0, 2.0);
    for (int k = 0; k < 50; ++k) {
      const State4<double> xc{ang(rng), ang(rng), rate(rng), rate(rng)};
      const double q5 = ang(rng), qd5 = rate(rng);
      const Vec5<double> q{xc[0], xc[1], C.L, C.L, q5}, qd{xc[2], xc[3], 0.0, 0.0, qd5};
      const auto M = five_link::mass_matrix(R, q);
      const auto Mc = compass::mass_matrix(C, xc[0], xc[1]);
      EXPECT_NEAR(M[0][0], Mc.m11, 1e-12);
      EXPECT_NEAR(M[0][1], Mc.m12, 1e-12);
      EXPECT_NEAR(M[1][0], Mc.m12, 1e-12);
      EXPECT_NEAR(M[1][1], Mc.m22, 1e-12);
      const auto h = five_link::bias_forces(R, q, qd);
      const auto hc = compass::bias_forces(C, xc);
      const double sh = std::max({1.0, std::abs(hc[0]), std::abs(hc[1])});
      EXPECT_LE(std::abs(h[0] - hc[0]) / sh, 1e-12) << "case " << k;
      EXPECT_LE(std::abs(h[1] - hc[1]) / sh, 1e-12) << "case " << k;
      // The energies and heights agree too.
      EXPECT_NEAR(five_link::gravity_potential(R, q), compass::potential(C, xc[0], xc[1]), 1e-12);
      EXPECT_NEAR(five_link::swing_foot_height(R, q), compass::swing_foot_height(C, xc), 1e-15);
      EXPECT_NEAR(five_link::hip_height(R, q), compass::hip_height(C, xc), 1e-15);
      // The heel strike (relabelled): the compass's R1 in (q1, q2); the torso keeps its rate.
      const State10<double> xm{q[0], q[1], q[2], q[3], q[4], qd[0], qd[1], qd[2], qd[3], qd[4]};
      const auto imp = five_link::impact(R, xm);
      const auto xcp = compass::impact_reset(C, xc);
      const auto rep = compass::impact_report(C, xc);
      const double sv = std::max({1.0, std::abs(xcp[2]), std::abs(xcp[3])});
      EXPECT_EQ(imp.x_plus[0], xcp[0]);
      EXPECT_EQ(imp.x_plus[1], xcp[1]);
      EXPECT_LE(std::abs(imp.x_plus[5] - xcp[2]) / sv, 1e-12) << "case " << k;
      EXPECT_LE(std::abs(imp.x_plus[6] - xcp[3]) / sv, 1e-12) << "case " << k;
      EXPECT_LE(std::abs(imp.x_plus[9] - qd5), 1e-12 * std::max(1.0, std::abs(qd5)));
      const double si =
          std::max({1.0, std::abs(rep.impulse_normal), std::abs(rep.impulse_tangent)});
      EXPECT_LE(std::abs(imp.foot_impulse.normal - rep.impulse_normal) / si, 1e-12);
      EXPECT_LE(std::abs(imp.foot_impulse.tangent - rep.impulse_tangent) / si, 1e-12);
      EXPECT_LE(std::abs(imp.trailing_foot_vn - rep.trailing_foot_vn) / sv, 1e-12);
      EXPECT_LE(std::abs(imp.kinetic_energy_loss - rep.energy_loss) /
                    std::max(1.0, std::abs(rep.energy_loss)),
                1e-12);
    }
  }
}

// ------------------------------------------------------------------------- scalar types

template <class T>
struct Everything {
  multibody::Matrix<T, 5, 5> M;
  Vec5<T> h, Qs, qdd;
  State10<T> f;
  T E;
  std::array<T, 2> com, vcom;
  five_link::GroundForce<T> F;
  T hsw, hhip, htorso;
  five_link::FiveLinkImpact<T> imp;
};

template <class T, class S>
Everything<T> evaluate_all(const BasicFiveLinkModel<S>& R, const State10<T>& x,
                           const Input4<T>& u) {
  const auto q = five_link::positions(x), qd = five_link::rates(x);
  return {five_link::mass_matrix(R, q),
          five_link::bias_forces(R, q, qd),
          five_link::spring_forces(R, q, qd),
          five_link::accelerations(R, q, qd, u),
          five_link::flow(R, x, u),
          five_link::energy(R, x),
          five_link::center_of_mass(R, q),
          five_link::com_velocity(R, q, qd),
          five_link::ground_reaction(R, q, qd, u),
          five_link::swing_foot_height(R, q),
          five_link::hip_height(R, q),
          five_link::torso_com_height(R, q),
          five_link::impact(R, x)};
}

/// Every number of an Everything<double>, in one order.
template <class T, class Get>
std::vector<double> flatten(const Everything<T>& e, Get get) {
  std::vector<double> v;
  for (const auto& row : e.M)
    for (const auto& m : row) v.push_back(get(m));
  for (const auto* a : {&e.h, &e.Qs, &e.qdd})
    for (const auto& y : *a) v.push_back(get(y));
  for (const auto& y : e.f) v.push_back(get(y));
  v.push_back(get(e.E));
  for (const auto& y : e.com) v.push_back(get(y));
  for (const auto& y : e.vcom) v.push_back(get(y));
  for (const auto& y : {e.F.normal, e.F.tangent, e.F.friction_margin, e.hsw, e.hhip, e.htorso})
    v.push_back(get(y));
  for (const auto& y : e.imp.qd_plus) v.push_back(get(y));
  for (const auto& y : e.imp.trailing_foot_velocity) v.push_back(get(y));
  for (const auto& y : e.imp.lock_impulse) v.push_back(get(y));
  for (const auto& y :
       {e.imp.foot_impulse.normal, e.imp.foot_impulse.tangent, e.imp.foot_impulse.friction_margin,
        e.imp.trailing_foot_vn, e.imp.kinetic_energy_loss})
    v.push_back(get(y));
  for (const auto& y : e.imp.x_plus) v.push_back(get(y));
  return v;
}

TEST(FiveLink, BatchLanesAreBitwiseEqualToDoubleWidth4) {
  SWC_SKIP_UNLESS_WIDTH(4);
#if XSIMD_WITH_FMA3_AVX2
  using B = Batch<4>;
  RandomStates rs;
  const FiveLinkModel R(sloped_params());
  alignas(64) double xs[10][4], us[4][4];
  std::array<State10<double>, 4> xl;
  std::array<Input4<double>, 4> ul;
  for (int l = 0; l < 4; ++l) {
    xl[l] = rs.state();
    ul[l] = rs.input();
    for (int i = 0; i < 10; ++i) xs[i][l] = xl[l][i];
    for (int i = 0; i < 4; ++i) us[i][l] = ul[l][i];
  }
  State10<B> xb;
  Input4<B> ub;
  for (int i = 0; i < 10; ++i) xb[i] = B::load_aligned(xs[i]);
  for (int i = 0; i < 4; ++i) ub[i] = B::load_aligned(us[i]);
  const auto eb = evaluate_all(R, xb, ub);
  for (int l = 0; l < 4; ++l) {
    const auto ed = evaluate_all(R, xl[l], ul[l]);
    const auto want = flatten(ed, [](double v) { return v; });
    const auto got = flatten(eb, [l](const B& v) {
      alignas(64) double o[4];
      v.store_aligned(o);
      return o[l];
    });
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i)
      EXPECT_TRUE(testing::same_bits(got[i], want[i]))
          << "lane " << l << " entry " << i << ": " << testing::bits_text(got[i]) << " vs "
          << testing::bits_text(want[i]);
  }
#endif
}

TEST(FiveLink, JetValuesEqualDoubleAndDerivativesEqualCentralDifferences) {
  using J = ceres::Jet<double, 10>;
  RandomStates rs;
  const FiveLinkModel R(sloped_params());
  for (int k = 0; k < 5; ++k) {
    const State10<double> x = rs.state();
    const Input4<double> u = rs.input();
    State10<J> xj;
    for (int i = 0; i < 10; ++i) xj[i] = J(x[i], i);
    const Input4<J> uj{J(u[0]), J(u[1]), J(u[2]), J(u[3])};
    const auto ej = evaluate_all(R, xj, uj);
    const auto ed = evaluate_all(R, x, u);
    const auto want = flatten(ed, [](double v) { return v; });
    const auto got = flatten(ej, [](const J& v) { return v.a; });
    // Not bitwise: ceres::Jet divides through the reciprocal (a * (1 / b)), double does not.
    EXPECT_LE(scaled_error(got, want), 1e-13);
    // d flow / dx and d impact_reset / dx against 4th-order central differences.
    for (int j = 0; j < 10; ++j) {
      const double hstep = 1e-3;
      auto at = [&](double d) {
        State10<double> y = x;
        y[j] += d;
        const auto f = five_link::flow(R, y, u);
        const auto r = five_link::impact_reset(R, y);
        std::array<double, 20> o;
        for (int i = 0; i < 10; ++i) o[i] = f[i], o[10 + i] = r[i];
        return o;
      };
      const auto p1 = at(hstep), m1 = at(-hstep), p2 = at(2 * hstep), m2 = at(-2 * hstep);
      for (int i = 0; i < 20; ++i) {
        const double fd = (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * hstep);
        const double jet = i < 10 ? ej.f[i].v[j] : ej.imp.x_plus[i - 10].v[j];
        EXPECT_LE(std::abs(jet - fd), 1e-8 * std::max(1.0, std::abs(fd)))
            << "output " << i << " input " << j;
      }
    }
  }
}

// ------------------------------------------------------------------------ parameters

TEST(FiveLinkParams, DefaultsAreTheIssuesAndNamesRoundTrip) {
  const FiveLinkParams P;
  EXPECT_EQ(five_link_parameter_list(),
            "r0, m_h, m_t, c, I_t, m_u, b_u, I_u, m_l, d_l, I_l, k_l, c_l, mu, g, slope");
  const double defaults[16] = {0.4, 1.0,  3.0,   0.2,  0.04, 0.8, 0.1,  0.004,
                               0.4, 0.15, 0.002, 2000, 0,    0.7, 9.81, 0};
  for (int i = 0; i < 16; ++i)
    EXPECT_EQ(five_link_parameter(P, FiveLinkParams::kNames[i]), defaults[i])
        << FiveLinkParams::kNames[i];
  FiveLinkParams Q;
  set_five_link_parameter(Q, "m_t", 4.0);
  EXPECT_EQ(Q.m_t, 4.0);
  EXPECT_NO_THROW(P.validate());
  try {
    set_five_link_parameter(Q, "mass", 1.0);
    FAIL() << "an unknown name must throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'mass' is unknown"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("k_l"), std::string::npos) << e.what();
  }
}

TEST(FiveLinkParams, ValidateNamesTheBadValueAndTheRange) {
  struct Bad {
    const char* name;
    double value;
    const char* expect;
  };
  for (const Bad& b : {Bad{"r0", 0.0, "r0 = 0 is invalid: expected r0 > 0"},
                       Bad{"m_l", 0.0, "m_l = 0 is invalid: expected m_l > 0"},
                       Bad{"m_t", -1.0, "m_t = -1 is invalid"},
                       Bad{"k_l", -5.0, "k_l = -5 is invalid: expected k_l >= 0"},
                       Bad{"mu", 0.0, "mu = 0 is invalid"},
                       Bad{"slope", 1.0, "slope = 1 is invalid: expected |slope| < pi/4"},
                       Bad{"g", std::nan(""), "g"}}) {
    FiveLinkParams P;
    set_five_link_parameter(P, b.name, b.value);
    try {
      P.validate();
      ADD_FAILURE() << b.name << " = " << b.value << " was accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(b.expect), std::string::npos) << e.what();
    }
    EXPECT_THROW(FiveLinkModel{P}, InvalidArgument);
  }
  FiveLinkParams P;
  P.I_t = 0.0;
  P.m_t = 0.0;
  EXPECT_THROW(P.validate(), InvalidArgument);  // the torso angle would carry no inertia
  P.m_t = 3.0;
  EXPECT_NO_THROW(P.validate());  // a point-mass torso at c = 0.2 is fine
}

}  // namespace
}  // namespace swc
