// swc/integrate/batch.h — many hybrid runs at once: SIMD across trajectories, all cores.
//
//   CompassSystem sys(config);
//   BatchOptions bo;  bo.integrator.t_end = 5.0;  bo.integrator.record_trajectory = false;
//   std::vector<std::array<double, 4>> x0s = ...;
//   BatchResult<4, int> r = swc::integrate_batch(sys, 0.0, x0s, bo,
//       [](std::size_t i, const HybridRunResult<4>& run) { return int(run.events.size()); });
//   // r.runs[i] and r.classes[i] belong to x0s[i], in input order.
//
// What it computes. Each initial state gets the DOP853 hybrid run of integrate_dop853 (same
// options, same event semantics, same terminations): the per-trajectory control logic is one
// HybridLane per trajectory (hybrid_lane.h), shared with the scalar driver. Only the arithmetic
// differs: W lanes' trial steps, error norms, step-size factors, dense outputs and guard samples
// are computed together on swc::Batch<W> (core/simd.h), with the same templated stages
// (dop853.h) and the same physics templates (Sys::rhs and Sys::guards on the batch type).
// Per-lane t and h: every lane has its own step size, accepts or rejects on its own, locates its
// own events (in double, on its own dense output), applies its own resets. A lane whose
// trajectory has ended is refilled from the queue at once.
//
// Agreement and determinism. A lane's arithmetic does not depend on its neighbours, on W or on
// the thread that ran it: sin and cos are one kernel for double and batches (core/math.h) and the
// library is compiled with -ffp-contract=off, so results are bitwise identical for every width,
// including width 1 (exactly integrate_dop853), and every thread count.
//
// Widths. BatchOptions::width = 0 takes the widest batch that both this translation unit's flags
// compile (kMaxBatchWidth) and the CPU runs (cpu_batch_width()); 1, 4 or 8 asks for one, and one
// that either lacks is refused (swc::InvalidArgument naming the widths available), never quietly
// run as another. resolve_batch_width(width) says which width a call will use.
//
// Parallelism. The inputs are cut into chunks of BatchOptions::chunk trajectories; the chunks are
// tasks for swc::parallel_for on BatchOptions::threads threads. Each chunk is one lane engine.
//
// Sys must satisfy the hybrid-system concept (hybrid/hybrid_system.h) with rhs and guards
// instantiable on Batch<W> (BatchableSystem). The classifier is called once per trajectory, in a
// worker thread, as classify(index, const HybridRunResult<N>&) and must be thread-safe (it may not
// write shared state); its result is stored in BatchResult::classes.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "swc/core/error.h"
#include "swc/core/parallel.h"
#include "swc/core/simd.h"
#include "swc/core/validate.h"
#include "swc/hybrid/hybrid_system.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/integrate/hybrid_run.h"

namespace swc {

struct BatchOptions {
  /// The options of every run. Set record_trajectory = false for large batches (memory).
  IntegratorOptions integrator = [] {
    IntegratorOptions o;
    o.record_trajectory = false;
    return o;
  }();
  int threads = 0;            ///< worker threads; 0 = all cores
  int width = 0;              ///< lanes per batch: 0 = widest available, 1 = scalar, 4 or 8
                              ///< (resolve_batch_width says which a call will use)
  std::size_t chunk = 512;    ///< at most this many trajectories per task, >= 1
  bool keep_messages = true;  ///< false drops each run's message (memory for huge batches)

  /// Throws swc::InvalidArgument naming the first bad option (a width not in {0, 1, 4, 8}
  /// included; whether this machine runs it is resolve_batch_width's question).
  void validate() const;
};

/// No classification: stores nothing per trajectory.
struct NoClassification {
  char operator()(std::size_t, const auto&) const { return 0; }
};

template <int N, class C>
struct BatchResult {
  std::vector<HybridRunResult<N>> runs;  ///< in input order
  std::vector<C> classes;                ///< classify's result per run, in input order
  int width = 1;                         ///< the lane width used
  int threads = 1;                       ///< the worker threads used
};

// Everything below depends on this translation unit's ISA flags (core/simd.h).
inline namespace SWC_ISA_NAMESPACE {

/// The lane width integrate_batch uses for BatchOptions::width = `requested` when called from
/// this translation unit: 0 resolves to the widest of 4 and 8 that is compiled here and that the
/// CPU runs (1 when neither is); 1, 4 and 8 are returned as given when available. Throws
/// swc::InvalidArgument naming `width`, the value and the widths available otherwise.
inline int resolve_batch_width(int requested) {
  const int available = std::min(kMaxBatchWidth, cpu_batch_width());
  if (requested == 0) return available >= 4 ? available : 1;
  const bool ok = requested == 1 || (requested == 4 && available >= 4) ||
                  (requested == 8 && available >= 8);
  if (!ok) {
    const std::string widths = std::string("1") + (available >= 4 ? ", 4" : "") +
                               (available >= 8 ? ", 8" : "");
    require(false, "width", requested,
            "0 (widest available) or one of the widths available here: " + widths +
                " (this code was compiled for width up to " + std::to_string(kMaxBatchWidth) +
                ", the CPU runs up to " + std::to_string(cpu_batch_width()) + ")");
  }
  return requested;
}

namespace batch_detail {

/// One chunk of trajectories through a W-lane engine; writes runs[i] and classes[i] of its own
/// indices only.
template <int W, class Sys, class C, class Classify>
void run_chunk(const Sys& sys, const IntegratorOptions& opt, double t0,
               std::span<const std::array<double, Sys::kDim>> x0, std::size_t begin,
               std::size_t end, bool keep_messages, const Classify& classify,
               std::vector<HybridRunResult<Sys::kDim>>& runs, std::vector<C>& classes) {
  constexpr int N = Sys::kDim;
  constexpr int G = Sys::kMaxGuards;
  constexpr int M = dop853::kGuardSubintervals;
  using B = Batch<W>;
  using Lane = dop853::HybridLane<Sys>;

  std::array<std::optional<Lane>, W> lanes;
  std::array<std::size_t, W> index{};
  std::array<dop853::StepRequest<N>, W> rq;
  std::array<dop853::StepOutcome<N, G>, W> out;
  std::size_t next = begin;

  const auto store = [&](int l) {
    HybridRunResult<N> r = lanes[l]->take_result();
    if (!keep_messages) std::string().swap(r.message);
    classes[index[l]] = classify(index[l], static_cast<const HybridRunResult<N>&>(r));
    runs[index[l]] = std::move(r);
    lanes[l].reset();
  };
  // Gives lane l its next step: from its current run, or from new runs off the queue.
  const auto next_request = [&](int l) {
    for (;;) {
      if (lanes[l] && lanes[l]->begin_step(rq[l])) return true;
      if (lanes[l]) store(l);
      if (next >= end) return false;
      index[l] = next;
      lanes[l].emplace(sys, opt, t0, x0[next]);
      ++next;
    }
  };

  const dop853::ControllerParams ctrl;
  alignas(64) double buf[W];
  const auto pack = [&](auto get) {
    for (int l = 0; l < W; ++l) buf[l] = get(l);
    return B::load_aligned(buf);
  };
  const auto f = [&](const B& t, const std::array<B, N>& x) { return sys.rhs(t, x); };

  std::array<bool, W> active{};
  for (;;) {
    int first = -1;
    for (int l = 0; l < W; ++l) {
      active[l] = next_request(l);
      if (active[l] && first < 0) first = l;
    }
    if (first < 0) break;
    // Idle lanes compute a copy of the first active lane's step; their results are dropped.
    const auto src = [&](int l) { return active[l] ? l : first; };
    const B t = pack([&](int l) { return rq[src(l)].t; });
    const B h = pack([&](int l) { return rq[src(l)].h; });
    const B t_new = pack([&](int l) { return rq[src(l)].t_new; });
    const B err_old = pack([&](int l) { return rq[src(l)].err_old; });
    std::array<B, N> x;
    dop853::Workspace<B, N> w;
    for (int n = 0; n < N; ++n) {
      x[n] = pack([&](int l) { return rq[src(l)].x[n]; });
      w.k[0][n] = pack([&](int l) { return rq[src(l)].k0[n]; });
    }
    dop853::trial_step(f, t, h, x, w);
    const B err = dop853::error_norm(x, w.y1, w.err5, w.err3, opt.rtol, opt.atol);
    // Clamp err away from 0 and infinity for the factor formulas (the lane uses them only when
    // err is finite); pow on a batch is the expensive part of the controller.
    const B err_c = xsimd::min(xsimd::max(err, B(1e-300)), B(1e300));
    const B fac = xsimd::select(err_c <= B(1.0), dop853::accept_factor(err_c, err_old, ctrl),
                                dop853::reject_factor(err_c, ctrl));
    w.k[12] = f(t_new, w.y1);
    dop853::DenseOutput<B, N, B> d;
    dop853::build_dense(f, t, h, x, w, d);
    std::array<std::array<B, G>, M> gs;
    for (int j = 1; j < M; ++j) {
      const double th = static_cast<double>(j) / M;
      gs[j - 1] = sys.guards(t + h * B(th), d.at_theta(B(th)));
    }
    gs[M - 1] = sys.guards(t_new, w.y1);

    // Scatter to the lanes.
    alignas(64) double e[W], fc[W];
    err.store_aligned(e);
    fac.store_aligned(fc);
    alignas(64) double y1[N][W], k12[N][W], r[8][N][W], g[M][G][W];
    for (int n = 0; n < N; ++n) {
      w.y1[n].store_aligned(y1[n]);
      w.k[12][n].store_aligned(k12[n]);
      for (int i = 0; i < 8; ++i) d.r[i][n].store_aligned(r[i][n]);
    }
    for (int j = 0; j < M; ++j)
      for (int i = 0; i < G; ++i) gs[j][i].store_aligned(g[j][i]);
    for (int l = 0; l < W; ++l) {
      if (!active[l]) continue;
      dop853::StepOutcome<N, G>& o = out[l];
      o.err = e[l];
      o.h_factor = fc[l];
      bool finite = std::isfinite(e[l]);
      for (int n = 0; n < N; ++n) finite = finite && std::isfinite(y1[n][l]);
      const bool accepted = finite && e[l] <= 1.0;
      if (accepted)
        for (int n = 0; n < N; ++n) finite = finite && std::isfinite(k12[n][l]);
      o.finite = finite;
      o.rhs_evaluations = accepted ? 15 : 11;  // as the scalar driver counts them
      if (accepted && finite) {
        for (int n = 0; n < N; ++n) {
          o.y1[n] = y1[n][l];
          o.k12[n] = k12[n][l];
          for (int i = 0; i < 8; ++i) o.dense.r[i][n] = r[i][n][l];
        }
        o.dense.t0 = rq[l].t;
        o.dense.h = rq[l].h;
        for (int j = 0; j < M; ++j)
          for (int i = 0; i < G; ++i) o.g[j][i] = g[j][i][l];
      }
      lanes[l]->end_step(rq[l], o);
    }
  }
}

/// Width 1: the scalar driver, lane by lane (exactly integrate_dop853).
template <class Sys, class C, class Classify>
void run_chunk_scalar(const Sys& sys, const IntegratorOptions& opt, double t0,
                      std::span<const std::array<double, Sys::kDim>> x0, std::size_t begin,
                      std::size_t end, bool keep_messages, const Classify& classify,
                      std::vector<HybridRunResult<Sys::kDim>>& runs, std::vector<C>& classes) {
  for (std::size_t i = begin; i < end; ++i) {
    HybridRunResult<Sys::kDim> r = integrate_dop853(sys, t0, x0[i], opt);
    if (!keep_messages) std::string().swap(r.message);
    classes[i] = classify(i, static_cast<const HybridRunResult<Sys::kDim>&>(r));
    runs[i] = std::move(r);
  }
}

}  // namespace batch_detail

/// The hybrid runs of sys from (t0, x0[i]) for every i (see the top of this header).
template <HybridSystem Sys, class Classify = NoClassification>
auto integrate_batch(const Sys& sys, double t0, std::span<const std::array<double, Sys::kDim>> x0,
                     const BatchOptions& bo, const Classify& classify = {}) {
  constexpr int N = Sys::kDim;
  using C =
      std::decay_t<decltype(classify(std::size_t{0}, std::declval<const HybridRunResult<N>&>()))>;
  static_assert(!std::is_same_v<C, bool>,
                "integrate_batch: the classifier returns bool; its results would go to a "
                "std::vector<bool>, which packs them into bits that the worker threads write at "
                "once (a data race): return char, int or an enum instead");
  bo.validate();
  const IntegratorOptions& opt = bo.integrator;
  opt.validate();
  require_finite("t0", t0);
  require(opt.t_end > t0, "t_end", opt.t_end, "t_end > t0 = " + format_double(t0));
  for (std::size_t i = 0; i < x0.size(); ++i)
    for (int k = 0; k < N; ++k)
      require_finite("x0[" + std::to_string(i) + "][" + std::to_string(k) + "]", x0[i][k]);

  BatchResult<N, C> res;
  res.runs.resize(x0.size());
  res.classes.resize(x0.size());
  res.width = resolve_batch_width(bo.width);
  // At most bo.chunk trajectories per task, and at least one task per thread when there are
  // enough trajectories (a small batch would otherwise be one task on one thread). Results do not
  // depend on the chunking.
  const std::size_t workers = static_cast<std::size_t>(resolve_threads(bo.threads));
  const std::size_t chunk =
      std::max<std::size_t>(1, std::min(bo.chunk, (x0.size() + workers - 1) / workers));
  const std::size_t n_tasks = (x0.size() + chunk - 1) / chunk;
  res.threads = static_cast<int>(std::min(workers, std::max<std::size_t>(n_tasks, 1)));
  parallel_for(n_tasks, bo.threads, [&](std::size_t task, int) {
    const std::size_t b = task * chunk, e = std::min(x0.size(), b + chunk);
    switch (res.width) {
#if XSIMD_WITH_AVX512F
      case 8:
        batch_detail::run_chunk<8, Sys, C>(sys, opt, t0, x0, b, e, bo.keep_messages, classify,
                                           res.runs, res.classes);
        return;
#endif
#if XSIMD_WITH_FMA3_AVX2
      case 4:
        batch_detail::run_chunk<4, Sys, C>(sys, opt, t0, x0, b, e, bo.keep_messages, classify,
                                           res.runs, res.classes);
        return;
#endif
      default:
        batch_detail::run_chunk_scalar<Sys, C>(sys, opt, t0, x0, b, e, bo.keep_messages, classify,
                                               res.runs, res.classes);
    }
  });
  return res;
}

}  // namespace SWC_ISA_NAMESPACE

}  // namespace swc
