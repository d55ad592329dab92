#include "swc/control/five_link_swc.h"

#include <cmath>
#include <numbers>

namespace swc::five_link_swc {

// Gauss-Legendre nodes by Newton's method on P_20 from the Chebyshev guess cos(pi (i - 1/4) /
// (n + 1/2)), P_n and P_n' by the three-term recurrence (Abramowitz & Stegun 25.4.29 for the
// weights w = 2 / ((1 - x^2) P_n'(x)^2)).
const std::array<std::array<double, 2>, 20>& gauss_legendre_20() {
  static const std::array<std::array<double, 2>, 20> table = [] {
    constexpr int n = 20;
    std::array<std::array<double, 2>, n> t{};
    for (int i = 0; i < n; ++i) {
      double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = x;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      // One more evaluation at the converged node for the weight.
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      t[i] = {x, 2.0 / ((1.0 - x * x) * dp * dp)};
    }
    return t;
  }();
  return table;
}

}  // namespace swc::five_link_swc
