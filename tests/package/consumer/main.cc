// Consumer of an installed swc: includes a public header, calls a compiled library function
// (CompassParams::validate) and evaluates the compass energy at two known states. It is compiled
// with the compiler's default -march (no ISA flag comes with swc::swc), so it also checks that the
// batched integrator it instantiates resolves the width of ITS OWN translation unit: width 0 runs
// scalar, width 4 is refused by name, and the runs equal the scalar integrator's bit for bit.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/simd.h"
#include "swc/hybrid/compass_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/integrate.h"
#include "swc/models/compass.h"

namespace {
int check_batch_width() {
  if (swc::kMaxBatchWidth != 0) {
    std::fprintf(stderr, "an ISA flag reached the consumer: kMaxBatchWidth = %d\n",
                 swc::kMaxBatchWidth);
    return 1;
  }
  swc::CompassSystemConfig config;
  const swc::CompassSystem sys(config);
  const std::vector<std::array<double, 4>> x0 = {{0.2, -0.2, 1.2, -0.2}, {0.25, -0.25, 1.0, 0.1}};
  swc::BatchOptions bo;
  bo.integrator.t_end = 2.0;
  bo.threads = 1;
  const auto r = swc::integrate_batch(sys, 0.0, std::span<const std::array<double, 4>>(x0), bo);
  if (r.width != 1) {
    std::fprintf(stderr, "width 0 resolved to %d in a baseline translation unit\n", r.width);
    return 1;
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    swc::IntegratorOptions o = bo.integrator;
    const auto s = swc::integrate_dop853(sys, 0.0, x0[i], o);
    if (std::memcmp(s.x_final.data(), r.runs[i].x_final.data(), sizeof(double) * 4) != 0) {
      std::fprintf(stderr, "batched run %zu differs from the scalar run\n", i);
      return 1;
    }
  }
  bo.width = 4;
  try {
    (void)swc::integrate_batch(sys, 0.0, std::span<const std::array<double, 4>>(x0), bo);
    std::fprintf(stderr, "width 4 accepted in a baseline translation unit\n");
    return 1;
  } catch (const swc::InvalidArgument& e) {
    if (std::string(e.what()).find("width") == std::string::npos) {
      std::fprintf(stderr, "the refusal does not name the width: %s\n", e.what());
      return 1;
    }
    std::printf("width 4 refused here (CPU runs up to %d): %s\n", swc::cpu_batch_width(),
                e.what());
  }
  return 0;
}
}  // namespace

int main() {
  // Fig. 5 of Hyon & Emura: m1 = 5, m2 = 1.2, L = 0.4, b = 0.2.
  swc::CompassParams P;
  P.m1 = 5.0;
  P.m2 = 1.2;
  P.L = 0.4;
  P.b = 0.2;
  P.validate();

  // Upright at rest: H0 = U(0, 0) = (m1 + 2 m2) g L - 2 m2 g b.
  const swc::State4<double> rest{0.0, 0.0, 0.0, 0.0};
  const double h_rest = swc::compass::energy(P, rest);
  const double h_rest_expected = (P.m1 + 2 * P.m2) * P.g * P.L - 2 * P.m2 * P.g * P.b;
  if (std::abs(h_rest - h_rest_expected) > 1e-12 * std::abs(h_rest_expected)) {
    std::fprintf(stderr, "H0(rest) = %.17g, expected %.17g\n", h_rest, h_rest_expected);
    return 1;
  }

  // The Fig. 5 initial state, canonical form (0.2, -0.2, 1.2, -0.2): energy must be finite and
  // above the double-support potential.
  const swc::State4<double> z0{0.2, -0.2, 1.2, -0.2};
  const auto x0 = swc::compass::to_velocity(P, z0);
  const double h0 = swc::compass::energy(P, x0);
  const double u0 = swc::compass::potential(P, z0[0], z0[1]);
  if (!std::isfinite(h0) || !(h0 > u0)) {
    std::fprintf(stderr, "H0(z0) = %.17g is not finite or not above U = %.17g\n", h0, u0);
    return 1;
  }

  // Bad input must come back as swc::InvalidArgument from the compiled library.
  swc::CompassParams bad = P;
  bad.b = 1.0;
  try {
    bad.validate();
    std::fprintf(stderr, "validate() accepted b > L\n");
    return 1;
  } catch (const swc::InvalidArgument& e) {
    std::printf("validate rejected b > L: %s\n", e.what());
  }

  if (check_batch_width() != 0) return 1;
  std::printf("H0(rest) = %.17g J, H0(z0) = %.17g J, Hc(z0) = %.17g J\n", h_rest, h0,
              swc::compass::controlled_energy(P, x0));
  return 0;
}
