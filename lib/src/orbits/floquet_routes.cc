#include "swc/orbits/floquet_routes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swc::orbits {

double max_multiplier_difference(const std::vector<std::complex<double>>& a,
                                 const std::vector<std::complex<double>>& b) {
  if (a.size() != b.size() || a.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<bool> used(b.size(), false);
  double worst = 0.0;
  for (const auto& x : a) {
    int best = -1;
    for (std::size_t j = 0; j < b.size(); ++j)
      if (!used[j] && (best < 0 || std::abs(b[j] - x) < std::abs(b[best] - x)))
        best = static_cast<int>(j);
    used[best] = true;
    worst = std::max(worst, std::abs(b[best] - x));
  }
  return worst;
}

FloquetRouteComparison<registry::FloquetX> compare_floquet_routes(
    const registry::OrbitOps& ops, const std::vector<double>& x_pre, int k,
    const FloquetOptions& options, const std::vector<FloquetMethod>& methods) {
  return compare_floquet_routes([&](const FloquetOptions& o) { return ops.floquet(x_pre, k, o); },
                                options, methods);
}

}  // namespace swc::orbits
