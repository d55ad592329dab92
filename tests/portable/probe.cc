// A batched run of the compass and of the five-link robot, printed exactly (hex floats): the same
// source is built twice, once against the native library and once for the baseline instruction
// set with only the library sources it needs (tests/portable/CMakeLists.txt, as -DSWC_NATIVE=OFF
// builds everything). Each copy checks that width 0 takes the widest width the CPU runs (the
// library's compiled kernels, chosen at run time) and that its runs equal width 1's bit for bit;
// CTest then compares the two copies' output byte for byte. Each copy also runs widths 4 and 8
// where the CPU runs them, which the baseline copy (kMaxBatchWidth = 0) can only do on the
// library's compiled kernels: a library system whose kernel declarations (swc/kind_kernels.h,
// through integrate/batch.h) were not visible would be refused width 4 here, not run slower.
#include <array>
#include <cstdio>
#include <cstring>
#include <span>
#include <vector>

#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/batch.h"

namespace {

template <int N>
bool same(const swc::HybridRunResult<N>& a, const swc::HybridRunResult<N>& b) {
  return a.termination == b.termination && a.t_final == b.t_final &&
         std::memcmp(a.x_final.data(), b.x_final.data(), sizeof(double) * N) == 0 &&
         a.events.size() == b.events.size() && a.steps == b.steps;
}

template <class Sys>
int run(const char* name, const Sys& sys, const std::vector<std::array<double, Sys::kDim>>& x0,
        double t_end) {
  constexpr int N = Sys::kDim;
  swc::BatchOptions bo;
  bo.integrator.t_end = t_end;
  bo.integrator.record_events = true;
  const auto span = std::span<const std::array<double, N>>(x0);
  const auto r = swc::integrate_batch(sys, 0.0, span, bo);
  bo.width = 1;
  const auto s = swc::integrate_batch(sys, 0.0, span, bo);
  const int cpu = swc::cpu_batch_width();
  if (r.width != (cpu >= 4 ? cpu : 1)) {
    std::fprintf(stderr, "%s: width 0 ran %d lanes; the CPU runs %d\n", name, r.width, cpu);
    return 1;
  }
  std::printf("%s: width %d\n", name, r.width);
  for (const int w : {4, 8}) {
    if (w > cpu) continue;
    bo.width = w;
    const auto rw = swc::integrate_batch(sys, 0.0, span, bo);
    for (std::size_t i = 0; i < x0.size(); ++i)
      if (rw.width != w || !same(rw.runs[i], s.runs[i])) {
        std::fprintf(stderr, "%s: run %zu at width %d (ran %d) differs from width 1\n", name, i, w,
                     rw.width);
        return 1;
      }
  }
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (!same(r.runs[i], s.runs[i])) {
      std::fprintf(stderr, "%s: run %zu at width %d differs from width 1\n", name, i, r.width);
      return 1;
    }
    const auto& q = r.runs[i];
    std::printf("%zu %d %zu %ld %a", i, static_cast<int>(q.termination), q.events.size(), q.steps,
                q.t_final);
    for (int k = 0; k < N; ++k) std::printf(" %a", q.x_final[k]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main() {
  swc::CompassSystemConfig c;
  c.model = {2.0, 1.2, 0.4, 0.2, 9.81, 0.0};
  c.controller = swc::ControllerKind::SwcPd;
  c.reset = swc::ResetKind::Impact;
  c.qbar = 0.3;
  c.gains = {400.0, 40.0};
  std::vector<std::array<double, 4>> xc;
  for (int i = 0; i < 24; ++i) {
    const double v = 0.5 + 0.125 * i;
    xc.push_back({-0.3, 0.3, v, -v});
  }
  std::vector<std::array<double, 10>> xf;
  for (int i = 0; i < 8; ++i)
    xf.push_back(
        {0.12 + 0.002 * i, -0.08 - 0.002 * i, 0.4, 0.38, 0.05, 0.3 + 0.01 * i, 0, 0, 0, 0});
  int status = run("compass", swc::CompassSystem(c), xc, 2.0);
  status |= run("five_link", swc::FiveLinkSystem(swc::FiveLinkParams{}), xf, 1.5);
  return status;
}
