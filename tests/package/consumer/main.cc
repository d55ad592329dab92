// Consumer of an installed swc: includes a public header, calls a compiled library function
// (CompassParams::validate) and evaluates the compass energy at two known states.
#include <cmath>
#include <cstdio>

#include "swc/core/error.h"
#include "swc/models/compass.h"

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

  std::printf("H0(rest) = %.17g J, H0(z0) = %.17g J, Hc(z0) = %.17g J\n", h_rest, h0,
              swc::compass::controlled_energy(P, x0));
  return 0;
}
