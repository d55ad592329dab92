// Consumer of an installed swc: includes a public header, calls a compiled library function
// (CompassParams::validate) and evaluates the compass energy at two known states. It is compiled
// with the compiler's default -march (no ISA flag comes with swc::swc), so it also checks run-time
// dispatch: its own translation unit compiles no batch width (kMaxBatchWidth = 0), yet a batched
// run of the compass uses the library's compiled kernels at the widest width the CPU runs, and
// the runs equal the scalar integrator's bit for bit; a width the CPU lacks is refused by name.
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
  const int cpu = swc::cpu_batch_width();
  const int expected = cpu >= 4 ? cpu : 1;
  if (r.width != expected) {
    std::fprintf(stderr, "width 0 resolved to %d, expected %d (the CPU runs up to %d)\n", r.width,
                 expected, cpu);
    return 1;
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    swc::IntegratorOptions o = bo.integrator;
    const auto s = swc::integrate_dop853(sys, 0.0, x0[i], o);
    if (std::memcmp(s.x_final.data(), r.runs[i].x_final.data(), sizeof(double) * 4) != 0 ||
        s.t_final != r.runs[i].t_final || s.events.size() != r.runs[i].events.size()) {
      std::fprintf(stderr, "batched run %zu (width %d) differs from the scalar run\n", i, r.width);
      return 1;
    }
  }
  for (int w : {4, 8}) {
    bo.width = w;
    try {
      const auto rw =
          swc::integrate_batch(sys, 0.0, std::span<const std::array<double, 4>>(x0), bo);
      if (cpu < w) {
        std::fprintf(stderr, "width %d accepted on a CPU that runs up to %d\n", w, cpu);
        return 1;
      }
      if (std::memcmp(rw.runs[0].x_final.data(), r.runs[0].x_final.data(), sizeof(double) * 4)) {
        std::fprintf(stderr, "width %d differs from width %d\n", w, r.width);
        return 1;
      }
      std::printf("width %d runs here through the library's kernel\n", w);
    } catch (const swc::InvalidArgument& e) {
      if (cpu >= w || std::string(e.what()).find("width") == std::string::npos) {
        std::fprintf(stderr, "width %d refused wrongly (CPU runs up to %d): %s\n", w, cpu,
                     e.what());
        return 1;
      }
      std::printf("width %d refused here (CPU runs up to %d): %s\n", w, cpu, e.what());
    }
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
