// swc/integrate/batch_kernel.h — the SIMD step kernel of the batched integrator: W DOP853 trial
// steps at once on swc::Batch<W>, from and into a StepBlock (step_block.h).
//
//   dop853::StepBlock<4, 4, 3> b = ...;              // filled by the lane logic (batch.h)
//   dop853::batch_step<4>(sys, rtol, atol, b);       // needs a TU compiled for AVX2 + FMA
//
// Per lane it computes exactly what the scalar driver computes (dop853_hybrid.h: compute_step)
// with the same templates on Batch<W> (trial_step, error_norm, the step-size factors, k12 =
// f(t_new, y1), build_dense, the guard samples), so every lane's bits equal integrate_dop853's:
// sin and cos share one kernel for double and batches (core/math.h) and -ffp-contract=off keeps
// the arithmetic as written. On top of that it flags, in SIMD, the lanes whose guard samples
// cannot contain a crossing (StepBlock::quiet), so that the lane logic skips their event search.
//
// Instruction sets. Batch<W> exists only where the translation unit's flags enable its ISA
// (core/simd.h), so this header is included by the library's per-ISA kernel translation units
// (lib/src/integrate/batch_kernels_<isa>.cc, compiled with -mavx2 -mfma or -mavx512f) and, for a
// system the library does not ship kernels for, by integrate_batch in a caller whose own flags
// enable the width. Every symbol the kernel instantiates carries the Batch type (its xsimd
// architecture) in its name, so kernels of different ISAs never stand in for each other or for
// baseline code at link time (checked by tests/integrate/batch_kernel_symbols_test.sh).
#pragma once

#include <array>

#include "swc/core/simd.h"
#include "swc/integrate/dop853.h"
#include "swc/integrate/step_block.h"

namespace swc::dop853 {

/// B is fixed by W; it is a template parameter so that the instantiation's name carries the
/// instruction set (the xsimd architecture of B).
template <int W, class Sys, class B = Batch<W>>
void batch_step(const Sys& sys, double rtol, double atol,
                StepBlock<W, Sys::kDim, Sys::kMaxGuards>& b) {
  constexpr int N = Sys::kDim;
  constexpr int G = Sys::kMaxGuards;
  constexpr int M = kGuardSubintervals;
  const auto f = [&](const B& t, const std::array<B, N>& x) { return sys.rhs(t, x); };

  const B t = B::load_aligned(b.t), h = B::load_aligned(b.h);
  const B t_new = B::load_aligned(b.t_new), err_old = B::load_aligned(b.err_old);
  std::array<B, N> x;
  Workspace<B, N> w;
  for (int n = 0; n < N; ++n) {
    x[n] = B::load_aligned(b.x[n]);
    w.k[0][n] = B::load_aligned(b.k0[n]);
  }
  trial_step(f, t, h, x, w);
  const B err = error_norm(x, w.y1, w.err5, w.err3, rtol, atol);
  // Clamp err away from 0 and infinity for the factor formulas (a lane uses them only when its
  // err is finite, and then they equal the scalar driver's); pow on a batch is the expensive part
  // of the controller, so both factors are computed and selected.
  const ControllerParams ctrl;
  const B err_c = xsimd::min(xsimd::max(err, B(1e-300)), B(1e300));
  const B fac =
      xsimd::select(err <= B(1.0), accept_factor(err_c, err_old, ctrl), reject_factor(err_c, ctrl));
  w.k[12] = f(t_new, w.y1);
  DenseOutput<B, N, B> d;
  build_dense(f, t, h, x, w, d);

  auto finite = xsimd::isfinite(err);
  auto finite_k12 = B(0.0) == B(0.0);
  for (int n = 0; n < N; ++n) {
    finite = finite & xsimd::isfinite(w.y1[n]);
    finite_k12 = finite_k12 & xsimd::isfinite(w.k[12][n]);
  }

  err.store_aligned(b.err);
  fac.store_aligned(b.h_factor);
  xsimd::select(finite, B(1.0), B(0.0)).store_aligned(b.finite);
  xsimd::select(finite_k12, B(1.0), B(0.0)).store_aligned(b.finite_k12);
  for (int n = 0; n < N; ++n) {
    w.y1[n].store_aligned(b.y1[n]);
    w.k[12][n].store_aligned(b.k12[n]);
    for (int i = 0; i < 8; ++i) d.r[i][n].store_aligned(b.r[i][n]);
  }
  if constexpr (G > 0) {
    std::array<std::array<B, G>, M> gs;
    for (int j = 1; j < M; ++j) {
      const double th = static_cast<double>(j) / M;
      gs[j - 1] = sys.guards(t + h * B(th), d.at_theta(B(th)));
    }
    gs[M - 1] = sys.guards(t_new, w.y1);
    auto quiet = B(0.0) == B(0.0);  // all true
    for (int i = 0; i < G; ++i) {
      B prev = B::load_aligned(b.g0[i]);
      for (int j = 0; j < M; ++j) {
        quiet = quiet & (prev * gs[j][i] > B(0.0));
        prev = gs[j][i];
        gs[j][i].store_aligned(b.g[j][i]);
      }
    }
    xsimd::select(quiet, B(1.0), B(0.0)).store_aligned(b.quiet);
  } else {
    B(1.0).store_aligned(b.quiet);
  }
}

}  // namespace swc::dop853
