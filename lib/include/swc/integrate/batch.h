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
// are computed together on swc::Batch<W> (core/simd.h) by one step kernel (batch_kernel.h), with
// the same templated stages (dop853.h) and the same physics templates (Sys::rhs and Sys::guards on
// the batch type). Per-lane t and h: every lane has its own step size, accepts or rejects on its
// own, locates its own events (in double, on its own dense output), applies its own resets. A lane
// whose trajectory has ended is refilled from the queue at once.
//
// The engine. The lanes' requests go to the kernel and its results come back in one
// structure-of-arrays block (step_block.h). The kernel also flags, in SIMD, the lanes whose guard
// samples cannot hold a crossing; those lanes skip the event search, and their dense output and
// interior guard samples are not copied out (the search would have found nothing, so the results
// are the same).
//
// Agreement and determinism. A lane's arithmetic does not depend on its neighbours, on W or on
// the thread that ran it: sin and cos are one kernel for double and batches (core/math.h) and the
// library is compiled with -ffp-contract=off, so results are bitwise identical for every width,
// including width 1 (exactly integrate_dop853), and every thread count.
//
// Widths and instruction sets. The library ships compiled step kernels for AVX2 + FMA (W = 4) and
// AVX-512 (W = 8) for its own systems (those a kind registers with BATCH_KERNELS,
// registry/kind_system.h: the compass, the five-link robot and its SWC closed loop; declared in
// the generated swc/kind_kernels.h, which this header includes, so that no batched call on them
// can miss them), built in their own translation units with those flags whatever the build's
// -march, and picks one at run time from what the CPU runs (cpu_batch_width()). So a portable
// build (-DSWC_NATIVE=OFF) runs the same kernels as a native one. For any other system the kernel
// is instantiated here, in the caller's translation unit, for the widths its flags compile
// (kMaxBatchWidth). BatchOptions::width = 0 takes the widest available; 1, 4 or 8 asks for one,
// and one that is not available is refused (swc::InvalidArgument naming the widths available),
// never quietly run as another. resolve_batch_width<Sys>(width) says which width a call will use.
//
// Parallelism. One lane engine per worker thread (BatchOptions::threads), all fed from one shared
// queue of trajectories, BatchOptions::chunk at a time: the lanes stay full until the queue is
// empty, and the engines finish together for any n.
//
// Sys must satisfy the hybrid-system concept (hybrid/hybrid_system.h) with rhs and guards
// instantiable on Batch<W> (BatchableSystem). The classifier is called once per trajectory, in a
// worker thread, as classify(index, const HybridRunResult<N>&) and must be thread-safe (it may not
// write shared state); its result is stored in BatchResult::classes.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <memory>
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
#include "swc/integrate/batch_kernel.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/dop853_hybrid.h"
#include "swc/integrate/hybrid_lane.h"
#include "swc/integrate/hybrid_run.h"
#include "swc/integrate/step_block.h"
#include "swc/kind_kernels.h"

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
  std::size_t chunk = 1;      ///< trajectories an engine claims from the shared queue at a
                              ///< time, >= 1 (results do not depend on it)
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

namespace batch_detail {

/// The instruction set of a width: the tag of the library's kernels for it (step_block.h).
template <int W>
using IsaOf = std::conditional_t<W == 8, dop853::IsaAvx512, dop853::IsaAvx2>;

template <int W, class Sys>
using Block = dop853::StepBlock<W, Sys::kDim, Sys::kMaxGuards>;

/// Whether the library ships a compiled W-lane step kernel for Sys: declared in swc/kind_kernels.h
/// (included above) for the kinds' systems, defined in the generated
/// batch_kernel_<system>_<isa>.cc; or declared by a project for its own system
/// (SWC_DECLARE_BATCH_KERNELS, step_block.h).
template <int W, class Sys>
concept LibraryKernel = requires(const Sys& s, Block<W, Sys>& b) {
  library_batch_step(IsaOf<W>{}, s, 0.0, 0.0, b);
};

/// The trajectories not yet started, shared by the engines of all threads: each claims `grab`
/// indices at a time, so that every engine keeps its lanes full until the queue runs dry and the
/// threads finish together (one tail per thread, whatever n).
struct Queue {
  std::atomic<std::size_t> next;
  std::size_t end;
  std::size_t grab;
};

/// One W-lane engine: runs trajectories off the queue until it is empty; writes runs[i] and
/// classes[i] of the indices it claimed only. The lane logic (HybridLane, double) runs here, in
/// this translation unit's instruction set; `step` computes the W trial steps of a StepBlock
/// (batch_kernel.h), in its own.
template <int W, class Sys, class C, class Classify, class Step>
void run_engine(const Sys& sys, const IntegratorOptions& opt, double t0,
                std::span<const std::array<double, Sys::kDim>> x0, Queue& queue, bool keep_messages,
                const Classify& classify, std::vector<HybridRunResult<Sys::kDim>>& runs,
                std::vector<C>& classes, const Step& step) {
  constexpr int N = Sys::kDim;
  constexpr int G = Sys::kMaxGuards;
  constexpr int M = dop853::kGuardSubintervals;
  using Lane = dop853::HybridLane<Sys>;

  std::array<std::optional<Lane>, W> lanes;
  std::array<std::size_t, W> index{};
  std::array<dop853::StepRequest<N>, W> rq;
  std::array<dop853::StepOutcome<N, G>, W> out;
  std::size_t mine = 0, mine_end = 0;  // the indices claimed and not yet started

  const auto store = [&](int l) {
    HybridRunResult<N> r = lanes[l]->take_result();
    if (!keep_messages) std::string().swap(r.message);
    classes[index[l]] = classify(index[l], static_cast<const HybridRunResult<N>&>(r));
    runs[index[l]] = std::move(r);
    lanes[l].reset();
  };
  const auto claim = [&]() -> bool {
    if (mine < mine_end) return true;
    mine = queue.next.fetch_add(queue.grab, std::memory_order_relaxed);
    mine_end = std::min(queue.end, mine + queue.grab);
    return mine < mine_end;
  };
  // Gives lane l its next step: from its current run, or from new runs off the queue.
  const auto next_request = [&](int l) {
    for (;;) {
      if (lanes[l] && lanes[l]->begin_step(rq[l])) return true;
      if (lanes[l]) store(l);
      if (!claim()) return false;
      index[l] = mine;
      lanes[l].emplace(sys, opt, t0, x0[mine]);
      ++mine;
    }
  };

  auto block = std::make_unique<Block<W, Sys>>();
  Block<W, Sys>& b = *block;
  const bool dense_always = opt.output_dt > 0.0;  // output samples read the dense output
  std::array<bool, W> active{};
  for (;;) {
    int first = -1;
    for (int l = 0; l < W; ++l) {
      active[l] = next_request(l);
      if (active[l] && first < 0) first = l;
    }
    if (first < 0) break;
    // Idle lanes compute a copy of the first active lane's step; their results are dropped.
    for (int l = 0; l < W; ++l) {
      const int s = active[l] ? l : first;
      const dop853::StepRequest<N>& q = rq[s];
      b.t[l] = q.t;
      b.h[l] = q.h;
      b.t_new[l] = q.t_new;
      b.err_old[l] = q.err_old;
      for (int n = 0; n < N; ++n) {
        b.x[n][l] = q.x[n];
        b.k0[n][l] = q.k0[n];
      }
      if constexpr (G > 0) {
        const auto& g0 = lanes[s]->guard_values();
        for (int i = 0; i < G; ++i) b.g0[i][l] = g0[i];
      }
    }
    step(sys, opt.rtol, opt.atol, b);

    for (int l = 0; l < W; ++l) {
      if (!active[l]) continue;
      dop853::StepOutcome<N, G>& o = out[l];
      const double e = b.err[l];
      o.err = e;
      o.h_factor = b.h_factor[l];
      const bool accepted = b.finite[l] != 0.0 && e <= 1.0;
      o.finite = b.finite[l] != 0.0 && (!accepted || b.finite_k12[l] != 0.0);
      o.rhs_evaluations = accepted ? 15 : 11;  // as the scalar driver counts them
      if (accepted && o.finite) {
        o.search = b.quiet[l] == 0.0 || lanes[l]->departing();
        for (int n = 0; n < N; ++n) {
          o.y1[n] = b.y1[n][l];
          o.k12[n] = b.k12[n][l];
        }
        if (o.search || dense_always) {
          for (int n = 0; n < N; ++n)
            for (int i = 0; i < 8; ++i) o.dense.r[i][n] = b.r[i][n][l];
          o.dense.t0 = rq[l].t;
          o.dense.h = rq[l].h;
        }
        if constexpr (G > 0) {
          for (int i = 0; i < G; ++i) o.g[M - 1][i] = b.g[M - 1][i][l];
          if (o.search)
            for (int j = 0; j < M - 1; ++j)
              for (int i = 0; i < G; ++i) o.g[j][i] = b.g[j][i][l];
        }
      }
      lanes[l]->end_step(rq[l], o);
    }
  }
}

/// Width 1: the scalar driver, trajectory by trajectory (exactly integrate_dop853).
template <class Sys, class C, class Classify>
void run_scalar(const Sys& sys, const IntegratorOptions& opt, double t0,
                std::span<const std::array<double, Sys::kDim>> x0, Queue& queue, bool keep_messages,
                const Classify& classify, std::vector<HybridRunResult<Sys::kDim>>& runs,
                std::vector<C>& classes) {
  for (;;) {
    const std::size_t b = queue.next.fetch_add(queue.grab, std::memory_order_relaxed);
    if (b >= queue.end) return;
    for (std::size_t i = b; i < std::min(queue.end, b + queue.grab); ++i) {
      HybridRunResult<Sys::kDim> r = integrate_dop853(sys, t0, x0[i], opt);
      if (!keep_messages) std::string().swap(r.message);
      classes[i] = classify(i, static_cast<const HybridRunResult<Sys::kDim>&>(r));
      runs[i] = std::move(r);
    }
  }
}

inline int resolve_width(int requested, int available, int compiled) {
  if (requested == 0) return available >= 4 ? available : 1;
  const bool ok =
      requested == 1 || (requested == 4 && available >= 4) || (requested == 8 && available >= 8);
  if (!ok) {
    const std::string widths =
        std::string("1") + (available >= 4 ? ", 4" : "") + (available >= 8 ? ", 8" : "");
    require(false, "width", requested,
            "0 (widest available) or one of the widths available here: " + widths +
                " (kernels compiled for width up to " + std::to_string(compiled) +
                ", the CPU runs up to " + std::to_string(cpu_batch_width()) + ")");
  }
  return requested;
}

}  // namespace batch_detail

// Everything below depends on this translation unit's ISA flags (core/simd.h).
inline namespace SWC_ISA_NAMESPACE {

/// The lane width integrate_batch uses for sys of type Sys and BatchOptions::width = `requested`
/// when called from this translation unit: 0 resolves to the widest of 4 and 8 that the CPU runs
/// and that has a kernel for Sys (the library's compiled kernels, or this translation unit's
/// flags), 1 when there is none; 1, 4 and 8 are returned as given when available. Throws
/// swc::InvalidArgument naming `width`, the value and the widths available otherwise.
template <class Sys>
int resolve_batch_width(int requested) {
  int compiled = kMaxBatchWidth;
  if constexpr (batch_detail::LibraryKernel<4, Sys>) compiled = std::max(compiled, 4);
  if constexpr (batch_detail::LibraryKernel<8, Sys>) compiled = std::max(compiled, 8);
  return batch_detail::resolve_width(requested, std::min(compiled, cpu_batch_width()), compiled);
}

/// The same for the library's systems with compiled kernels (compass, five-link robot and its SWC
/// closed loop), which ship kernels for every width: the widths the CPU runs.
inline int resolve_batch_width(int requested) {
  return batch_detail::resolve_width(requested, cpu_batch_width(), 8);
}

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
  res.width = resolve_batch_width<Sys>(bo.width);
  // One engine per worker thread, all fed from one queue (Queue); results do not depend on which
  // engine or lane ran a trajectory.
  const std::size_t workers = static_cast<std::size_t>(resolve_threads(bo.threads));
  const std::size_t n_engines = std::max<std::size_t>(1, std::min(workers, x0.size()));
  res.threads = static_cast<int>(n_engines);
  batch_detail::Queue queue{{0}, x0.size(), bo.chunk};
  parallel_for(n_engines, bo.threads, [&](std::size_t, int) {
    const auto engine = [&]<int W>(std::integral_constant<int, W>) {
      if constexpr (batch_detail::LibraryKernel<W, Sys>) {
        const auto step = [](const Sys& s, double rt, double at, batch_detail::Block<W, Sys>& b) {
          library_batch_step(batch_detail::IsaOf<W>{}, s, rt, at, b);
        };
        batch_detail::run_engine<W, Sys, C>(sys, opt, t0, x0, queue, bo.keep_messages, classify,
                                            res.runs, res.classes, step);
      } else if constexpr (kMaxBatchWidth >= W) {
        const auto step = [](const Sys& s, double rt, double at, batch_detail::Block<W, Sys>& b) {
          dop853::batch_step<W>(s, rt, at, b);
        };
        batch_detail::run_engine<W, Sys, C>(sys, opt, t0, x0, queue, bo.keep_messages, classify,
                                            res.runs, res.classes, step);
      }
    };
    switch (res.width) {
      case 8: engine(std::integral_constant<int, 8>{}); return;
      case 4: engine(std::integral_constant<int, 4>{}); return;
      default:
        batch_detail::run_scalar<Sys, C>(sys, opt, t0, x0, queue, bo.keep_messages, classify,
                                         res.runs, res.classes);
    }
  });
  return res;
}

}  // namespace SWC_ISA_NAMESPACE

}  // namespace swc
