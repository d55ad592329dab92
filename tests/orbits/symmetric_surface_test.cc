// The distribution of symmetric_surface (orbits/symmetric_surface.h): the exact encoding of a
// SurfacePoint, and the same bits from the session maps whatever their block sizes and the order
// in which the blocks are computed; the status cells of failed points. (Shooting, the Fix(R)
// route and a small surface: tests/orbits/shooting_test.cc; the multipliers:
// tests/orbits/stride_sensitivity_test.cc, SymmetricMultipliers.)
#include "swc/orbits/symmetric_surface.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "common/bitwise.h"
#include "common/reversed_transport.h"
#include "swc/core/bytes.h"
#include "swc/run/session.h"

namespace swc::orbits {
namespace {

using swc::testing::bits_text;
using swc::testing::same_bits;

const CompassParams kFig3{};  // m1 2, m2 1.2, L 0.4, b 0.2, g 9.81, level ground

double bits(std::uint64_t u) {
  return std::bit_cast<double>(u);
}

/// A point with no field at its default: NaNs with payloads (positive and negative), signed
/// zeros, infinities, a subnormal, strings with a NUL, a comma and non-ASCII bytes.
SurfacePoint distinctive_point() {
  SurfacePoint p;
  p.z = {bits(0x7ff800000000beefull), -0.0, std::numeric_limits<double>::denorm_min(),
         -std::numeric_limits<double>::infinity()};
  p.period = 0.1 + 0.2;
  p.H0 = bits(0xfff8000000000123ull);  // a negative NaN with payload
  p.family = -1.0 / 3.0;
  p.residual = std::numeric_limits<double>::infinity();
  p.method = std::string("fix\0R, \xc3\xa9", 9);
  p.status = SurfaceStatus::FixRNotSymmetric;
  p.shooting_status = FixedPointStatus::MapFailureAtSolution;
  p.map_status = SectionStatus::EventTimeFailure;
  p.converged = true;
  p.iterations = 123456789;
  p.jacobian_rank = -7;
  p.column = 42;
  p.route_difference = -0.0;
  p.w_p = {std::numeric_limits<double>::max(), bits(0x7ff8000000000001ull)};
  p.floquet_status = FloquetStatus::SectionFailureInDerivative;
  p.floquet_cause = "cause,\nwith \"quotes\"";
  p.lambda = {std::complex<double>{bits(0x7ff80000000000aaull), -0.0},
              std::complex<double>{-0.0, bits(0xfff80000000000bbull)},
              std::complex<double>{1e-310, -2.5}};
  p.classification = FloquetClass::Stable;
  p.certificate = bits(0x8000000000000001ull);  // the negative subnormal closest to 0
  return p;
}

::testing::AssertionResult SamePoint(const SurfacePoint& a, const SurfacePoint& b) {
  auto fail = [] { return ::testing::AssertionFailure(); };
  if (!same_bits(a.z, b.z)) return fail() << "z " << bits_text(a.z) << " vs " << bits_text(b.z);
  const std::pair<const char*, std::pair<double, double>> scalars[] = {
      {"period", {a.period, b.period}},
      {"H0", {a.H0, b.H0}},
      {"family", {a.family, b.family}},
      {"residual", {a.residual, b.residual}},
      {"route_difference", {a.route_difference, b.route_difference}},
      {"certificate", {a.certificate, b.certificate}}};
  for (const auto& [name, v] : scalars)
    if (!same_bits(v.first, v.second))
      return fail() << name << " " << bits_text(v.first) << " vs " << bits_text(v.second);
  if (a.method != b.method) return fail() << "method '" << a.method << "' vs '" << b.method << "'";
  if (a.status != b.status)
    return fail() << "status " << to_string(a.status) << " vs " << to_string(b.status);
  if (a.shooting_status != b.shooting_status) return fail() << "shooting_status";
  if (a.map_status != b.map_status) return fail() << "map_status";
  if (a.converged != b.converged) return fail() << "converged";
  if (a.iterations != b.iterations)
    return fail() << "iterations " << a.iterations << " vs " << b.iterations;
  if (a.jacobian_rank != b.jacobian_rank) return fail() << "jacobian_rank";
  if (a.column != b.column) return fail() << "column " << a.column << " vs " << b.column;
  if (!same_bits(a.w_p, b.w_p))
    return fail() << "w_p " << bits_text(a.w_p) << " vs " << bits_text(b.w_p);
  if (a.floquet_status != b.floquet_status) return fail() << "floquet_status";
  if (a.floquet_cause != b.floquet_cause) return fail() << "floquet_cause";
  for (int k = 0; k < 3; ++k)
    if (!same_bits(a.lambda[k].real(), b.lambda[k].real()) ||
        !same_bits(a.lambda[k].imag(), b.lambda[k].imag()))
      return fail() << "lambda[" << k << "] " << bits_text(a.lambda[k].real()) << " "
                    << bits_text(a.lambda[k].imag()) << " vs " << bits_text(b.lambda[k].real())
                    << " " << bits_text(b.lambda[k].imag());
  if (a.classification != b.classification) return fail() << "classification";
  return ::testing::AssertionSuccess();
}

TEST(SurfacePointCodec, RoundTripsEveryFieldBitForBit) {
  const SurfacePoint p = distinctive_point();
  ByteWriter w;
  encode(w, p);
  encode(w, SurfacePoint{});  // a second point after it: the first must end where it should
  const std::string bytes = std::move(w).str();
  ByteReader r(bytes);
  const SurfacePoint q = decode_surface_point(r);
  const SurfacePoint d = decode_surface_point(r);
  r.expect_end();
  EXPECT_TRUE(SamePoint(q, p));
  EXPECT_TRUE(SamePoint(d, SurfacePoint{}));
  // The check itself sees a changed field (so the comparison above can fail).
  SurfacePoint changed = p;
  changed.lambda[2] = {1e-310, 2.5};
  EXPECT_FALSE(SamePoint(changed, p));
  changed = p;
  changed.route_difference = 0.0;  // +0 for -0
  EXPECT_FALSE(SamePoint(changed, p));
  // A cut encoding is refused.
  ByteReader cut(std::string_view(bytes).substr(0, 40));
  EXPECT_THROW(decode_surface_point(cut), std::runtime_error);
}

TEST(SymmetricSurface, SameBitsWhateverTheBlocksAndTheirOrder) {
  SurfaceOptions o;
  o.scan_n1 = 21;
  o.scan_n2 = 41;
  o.n_q1 = 3;
  o.n_family = 4;
  o.n_cross_checks = 3;
  o.threads = 2;
  const SurfaceResult a = symmetric_surface(kFig3, o);  // the default (local) session
  ASSERT_GT(a.grid_converged, 0);
  ASSERT_GT(a.floquet_ok, 0);
  ASSERT_EQ(a.fixr.size(), 3u);

  // Small blocks, computed last first, on one thread.
  SurfaceOptions s = o;
  s.scan_block = 7;
  s.grid_block = 1;
  s.floquet_block = 2;
  s.cross_block = 1;
  s.threads = 1;
  swc::testing::ReversedTransport t;
  run::Session session({}, &t);
  run::ScopedSession use(session);
  const SurfaceResult b = symmetric_surface(kFig3, s);
  // Every phase went through the session: one block per 7 starts, per column, per 2 analysed
  // points and per cross-check.
  const auto up = [](int n, int k) { return static_cast<std::uint64_t>((n + k - 1) / k); };
  EXPECT_EQ(session.blocks_computed(),
            up(b.scan_points, 7) + up(o.n_q1, 1) + up(b.floquet_ok, 2) + up(3, 1));

  ASSERT_EQ(a.grid.size(), b.grid.size());
  for (std::size_t i = 0; i < a.grid.size(); ++i)
    EXPECT_TRUE(SamePoint(a.grid[i], b.grid[i])) << "grid point " << i;
  ASSERT_EQ(b.fixr.size(), a.fixr.size());
  ASSERT_EQ(b.cross_shoot.size(), a.cross_shoot.size());
  for (std::size_t k = 0; k < a.fixr.size(); ++k) {
    EXPECT_TRUE(SamePoint(a.fixr[k], b.fixr[k])) << "cross-check " << k;
    EXPECT_TRUE(SamePoint(a.cross_shoot[k], b.cross_shoot[k])) << "cross-check " << k;
  }
  EXPECT_EQ(a.scan_points, b.scan_points);
  EXPECT_EQ(a.scan_valid, b.scan_valid);
  EXPECT_EQ(a.grid_converged, b.grid_converged);
  EXPECT_EQ(a.grid_rank_one, b.grid_rank_one);
  EXPECT_EQ(a.cross_converged, b.cross_converged);
  EXPECT_EQ(a.floquet_ok, b.floquet_ok);
  EXPECT_EQ(a.n_parabolic, b.n_parabolic);
  EXPECT_EQ(a.n_inside, b.n_inside);
  for (const auto& [x, y] : {std::pair{a.scan_q1_min, b.scan_q1_min},
                             {a.scan_q1_max, b.scan_q1_max},
                             {a.grid_q1_min, b.grid_q1_min},
                             {a.grid_q1_max, b.grid_q1_max},
                             {a.max_residual, b.max_residual},
                             {a.max_route_difference, b.max_route_difference},
                             {a.max_certificate, b.max_certificate},
                             {a.max_unit_defect, b.max_unit_defect}})
    EXPECT_TRUE(same_bits(x, y)) << bits_text(x) << " vs " << bits_text(y);
}

TEST(SymmetricSurface, StatusCellsSayWhichStageFailedAndHow) {
  // A shooting start off the surface: q1* = 1.6 > pi/2, the hip is below the ground after R and
  // the fall guard ends the first map.
  const FixedPointSummary<4> s =
      symmetric_fixed_point(kFig3, 1.6, 0.5, 4.0, SurfaceOptions::default_shooting());
  ASSERT_EQ(s.status, FixedPointStatus::MapFailureAtStart);
  ASSERT_EQ(s.map_status, SectionStatus::Terminal);
  EXPECT_EQ(shooting_status_text(s.status, s.map_status), "section_terminal");
  EXPECT_EQ(shooting_status_text(FixedPointStatus::MapFailureAtSolution, SectionStatus::NoEvent),
            "section_no_event_at_solution");
  EXPECT_EQ(shooting_status_text(FixedPointStatus::NoConvergence, SectionStatus::Ok),
            "no_convergence");
  EXPECT_EQ(shooting_status_text(FixedPointStatus::Converged, SectionStatus::Ok), "converged");
  SurfacePoint p;
  p.status = SurfaceStatus::ShootingFailure;
  p.shooting_status = s.status;
  p.map_status = s.map_status;
  EXPECT_EQ(p.status_text(), "section_terminal");
  p.status = SurfaceStatus::FixRStrideFailure;
  p.map_status = SectionStatus::StepFailure;
  EXPECT_EQ(p.status_text(), "fixR_section_step_failure");
  p.status = SurfaceStatus::FixRFell;
  EXPECT_EQ(p.status_text(), "fixR_fell");
}

TEST(SymmetricSurface, RejectsBadBlockSizes) {
  SurfaceOptions o;
  o.grid_block = 0;
  EXPECT_THROW(symmetric_surface(kFig3, o), std::invalid_argument);
  EXPECT_THROW(fixr_points(kFig3, {{0.0, -1.0}}, MapOptions{}, 1e-10, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace swc::orbits
