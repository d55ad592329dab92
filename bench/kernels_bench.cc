// bench/kernels_bench.cc — the kernels under the batched integrator, per trajectory:
//   * one rhs evaluation of the SWC-PD compass on double, Batch<4>, Batch<8>;
//   * one DOP853 trial step (12 stages + error norm) on double and on the batches;
//   * integrate_batch on 1024 trajectories of the `swc bench` workload, 1 thread and all threads;
//   * one rhs evaluation of the passive five-link robot (hybrid/five_link_system.h, the default
//     robot: CRBA + RNEA on its 5-body tree, an LDL^T solve) on double, Batch<4>, Batch<8>.
// items_per_second is trajectories (lanes) per second, so the columns compare directly.
#include <benchmark/benchmark.h>

#include <array>
#include <span>
#include <vector>

#include "swc/core/parallel.h"
#include "swc/core/simd.h"
#include "swc/hybrid/compass_system.h"
#include "swc/hybrid/five_link_system.h"
#include "swc/integrate/batch.h"
#include "swc/integrate/dop853.h"

namespace {

using swc::Batch;

// The `swc bench` workload: Fig. 3 model, SWC-PD, qbar 0.3, Kp 400, Kd 40, impact reset.
const swc::CompassSystem& bench_system() {
  static const swc::CompassSystem sys = [] {
    swc::CompassSystemConfig c;
    c.model.m1 = 2.0;
    c.model.m2 = 1.2;
    c.model.L = 0.4;
    c.model.b = 0.2;
    c.model.g = 9.81;
    c.controller = swc::ControllerKind::SwcPd;
    c.reset = swc::ResetKind::Impact;
    c.qbar = 0.3;
    c.gains.kp = 400.0;
    c.gains.kd = 40.0;
    return swc::CompassSystem(c);
  }();
  return sys;
}

std::vector<std::array<double, 4>> workload(std::size_t n) {
  std::vector<std::array<double, 4>> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = 0.5 + 3.0 * static_cast<double>(i) / static_cast<double>(n - 1);
    x[i] = {-0.3, 0.3, v, -v};
  }
  return x;
}

/// The scalar of W lanes: double for 1, Batch<W> otherwise (named only where the build has it: a
/// portable build, -DSWC_NATIVE=OFF, has no Batch<4> in this translation unit).
template <int W>
struct Lanes {
  using type = Batch<W>;
};
template <>
struct Lanes<1> {
  using type = double;
};

template <class T>
std::array<T, 4> state(double s) {
  return {T(-0.3 + 0.01 * s), T(0.3 - 0.01 * s), T(1.5), T(-1.5)};
}

template <int W>
void BM_Rhs(benchmark::State& st) {
  const auto& sys = bench_system();
  using T = typename Lanes<W>::type;
  auto x = state<T>(1.0);
  const T t(0.0);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    auto f = sys.rhs(t, x);
    benchmark::DoNotOptimize(f);
  }
  st.SetItemsProcessed(st.iterations() * W);
}

template <int W>
void BM_Dop853Step(benchmark::State& st) {
  const auto& sys = bench_system();
  using T = typename Lanes<W>::type;
  const auto f = [&](const T& t, const std::array<T, 4>& x) { return sys.rhs(t, x); };
  auto x = state<T>(1.0);
  const T t(0.0), h(1e-3);
  swc::dop853::Workspace<T, 4> w;
  w.k[0] = f(t, x);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    swc::dop853::trial_step(f, t, h, x, w);
    const T err = swc::dop853::error_norm(x, w.y1, w.err5, w.err3, 1e-10, 1e-12);
    benchmark::DoNotOptimize(err);
    benchmark::DoNotOptimize(w.y1);
  }
  st.SetItemsProcessed(st.iterations() * W);
}

void BM_IntegrateBatch(benchmark::State& st) {
  const auto& sys = bench_system();
  const auto x0 = workload(1024);
  swc::BatchOptions bo;
  bo.integrator.t_end = 5.0;
  bo.threads = static_cast<int>(st.range(0));
  bo.width = static_cast<int>(st.range(1));
  for (auto _ : st) {
    auto r = swc::integrate_batch(sys, 0.0, std::span<const std::array<double, 4>>(x0), bo);
    benchmark::DoNotOptimize(r.runs.data());
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(x0.size()));
}

// The passive five-link robot with its default parameters, from a mid-stance state whose lanes
// differ slightly (so that no lane is a copy of another).
template <int W>
void BM_FiveLinkRhs(benchmark::State& st) {
  static const swc::FiveLinkSystem sys;
  using T = typename Lanes<W>::type;
  const auto lanes = [](double base, double step) {
    if constexpr (W == 1) {
      return base;
    } else {
      alignas(64) double v[W];
      for (int l = 0; l < W; ++l) v[l] = base + step * l;
      return T::load_aligned(v);
    }
  };
  std::array<T, 10> x{lanes(0.12, 1e-3), lanes(-0.08, 1e-3), lanes(0.39, 1e-4), lanes(0.4, 1e-4),
                      lanes(0.05, 1e-3), lanes(0.3, 1e-2),   lanes(-0.5, 1e-2), lanes(0.01, 1e-3),
                      lanes(0.0, 1e-3),  lanes(0.1, 1e-2)};
  const T t(0.0);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    auto f = sys.rhs(t, x);
    benchmark::DoNotOptimize(f);
  }
  st.SetItemsProcessed(st.iterations() * W);
}

}  // namespace

BENCHMARK(BM_Rhs<1>)->Name("rhs/double");
#if XSIMD_WITH_FMA3_AVX2
BENCHMARK(BM_Rhs<4>)->Name("rhs/Batch<4>");
BENCHMARK(BM_Dop853Step<4>)->Name("dop853_step/Batch<4>");
#endif
#if XSIMD_WITH_AVX512F
BENCHMARK(BM_Rhs<8>)->Name("rhs/Batch<8>");
BENCHMARK(BM_Dop853Step<8>)->Name("dop853_step/Batch<8>");
#endif
BENCHMARK(BM_Dop853Step<1>)->Name("dop853_step/double");
BENCHMARK(BM_FiveLinkRhs<1>)->Name("five_link_rhs/double");
#if XSIMD_WITH_FMA3_AVX2
BENCHMARK(BM_FiveLinkRhs<4>)->Name("five_link_rhs/Batch<4>");
#endif
#if XSIMD_WITH_AVX512F
BENCHMARK(BM_FiveLinkRhs<8>)->Name("five_link_rhs/Batch<8>");
#endif
// Args: threads (0 = all cores), width (0 = widest, 1 = scalar path).
BENCHMARK(BM_IntegrateBatch)
    ->Name("integrate_batch_1024")
    ->ArgNames({"threads", "width"})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
