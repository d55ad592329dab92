// swc/integrate/step_block.h — the W trial steps of a batched DOP853 engine in structure-of-arrays
// form: what the lane logic (in double, any instruction set) hands the SIMD step kernel, and what
// the kernel hands back. Every array is [component][lane]: column l belongs to lane l, and each
// row is one aligned SIMD load or store of W doubles.
//
//   StepBlock<4, 4, 3> b;          // W = 4 lanes, N = 4 states, G = 3 guards
//   b.t[l] = ...; b.x[n][l] = ...;  // the lane's StepRequest and its guard values at (t, x)
//   kernel(sys, rtol, atol, b);     // batch_kernel.h: the step of every lane at once
//   if (b.finite[l] != 0.0 && b.err[l] <= 1.0) ... b.y1[n][l] ...
//
// This header depends on no instruction set: a translation unit compiled for the baseline
// (x86-64, SSE2) fills and reads blocks, while the kernels that compute them are compiled for
// AVX2 or AVX-512 in their own translation units and chosen at run time (integrate/batch.h).
#pragma once

namespace swc::dop853 {

/// Guards are sampled at the ends of every accepted step and at this many minus one interior
/// points of its dense output.
inline constexpr int kGuardSubintervals = 4;

/// The tags of the library's compiled step kernels (library_batch_step overloads).
struct IsaAvx2 {};    ///< W = 4: AVX2 + FMA
struct IsaAvx512 {};  ///< W = 8: AVX-512F

template <int W, int N, int G>
struct alignas(64) StepBlock {
  static constexpr int M = kGuardSubintervals;
  static constexpr int kGuardRows = G > 0 ? G : 1;  ///< array extent (zero-size arrays are not C++)

  // In: the lane's StepRequest (hybrid_lane.h) and its guard values at the step start.
  alignas(64) double t[W];
  alignas(64) double h[W];
  alignas(64) double t_new[W];
  alignas(64) double err_old[W];
  alignas(64) double x[N][W];
  alignas(64) double k0[N][W];  ///< f(t, x)
  alignas(64) double g0[kGuardRows][W];

  // Out.
  alignas(64) double err[W];         ///< Hairer's error norm of the trial step
  alignas(64) double h_factor[W];    ///< h_new / h (accept or reject factor, as StepOutcome)
  alignas(64) double finite[W];      ///< 1 where err and every y1[n] are finite, else 0
  alignas(64) double finite_k12[W];  ///< 1 where every k12[n] is finite, else 0
  /// 1 where no guard can have crossed in the step: for every guard i, each consecutive pair of
  /// its M + 1 samples (g0, then g[0..M-1]) has a product > 0 (both nonzero, one sign), so no
  /// crossing in any direction is possible (event_rules.h: a crossing needs a sign change or a
  /// landing on zero); else 0. NaN samples count as possible crossings.
  alignas(64) double quiet[W];
  alignas(64) double y1[N][W];
  alignas(64) double k12[N][W];            ///< f(t_new, y1)
  alignas(64) double r[8][N][W];           ///< dense-output coefficients (DenseOutput::r)
  alignas(64) double g[M][kGuardRows][W];  ///< g[j-1]: at theta = j / M; g[M-1] at (t_new, y1)
};

}  // namespace swc::dop853

/// Declares, inside namespace swc, the compiled step kernels of system type SYS for both
/// instruction sets (integrate/batch.h finds them by argument-dependent lookup and calls them when
/// the CPU runs the width). The library's own systems do not use these two macros by hand: a
/// kind's registration says BATCH_KERNELS for a system (registry/kind_system.h) and the build
/// generates the declarations (swc/kind_kernels.h, which batch.h includes) and the definitions.
/// A project of its own (find_package(swc)) does the same for its system with them, both inside
/// namespace swc:
///
///   // my_walker.h, after the system: visible wherever integrate_batch is called on it (where it
///   // is not, that call compiles the kernel for the caller's own flags instead):
///   namespace swc { SWC_DECLARE_BATCH_KERNELS(::mine::MyWalker) }
///   // my_walker_avx2.cc, compiled with -mavx2 -mfma (and my_walker_avx512.cc with -mavx512f:
///   // IsaAvx512, 8):
///   #include "my_walker.h"
///   #include "swc/integrate/batch_kernel.h"
///   namespace swc { SWC_DEFINE_BATCH_KERNEL(::mine::MyWalker, IsaAvx2, 4) }
#define SWC_DECLARE_BATCH_KERNELS(SYS)                                         \
  namespace dop853 {                                                           \
  void library_batch_step(IsaAvx2, const SYS& sys, double rtol, double atol,   \
                          StepBlock<4, SYS::kDim, SYS::kMaxGuards>& block);    \
  void library_batch_step(IsaAvx512, const SYS& sys, double rtol, double atol, \
                          StepBlock<8, SYS::kDim, SYS::kMaxGuards>& block);    \
  }

/// Defines, inside namespace swc, the W-lane kernel of SYS for ISA (IsaAvx2 with W = 4, IsaAvx512
/// with W = 8) in a translation unit that includes integrate/batch_kernel.h and is compiled with
/// that instruction set's flags.
#define SWC_DEFINE_BATCH_KERNEL(SYS, ISA, W)                                 \
  namespace dop853 {                                                         \
  void library_batch_step(ISA, const SYS& sys, double rtol, double atol,     \
                          StepBlock<W, SYS::kDim, SYS::kMaxGuards>& block) { \
    batch_step<W>(sys, rtol, atol, block);                                   \
  }                                                                          \
  }
