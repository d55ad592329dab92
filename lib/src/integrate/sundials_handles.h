// lib/src/integrate/sundials_handles.h (private) — RAII owners of the SUNDIALS handles that the
// CVODES backend (cvodes.cc) and the CVODES forward-sensitivity route
// (orbits/stride_sensitivity.cc) create: each frees its handle with the matching SUNDIALS call.
// Include only from .cc files that already include the SUNDIALS headers.
#pragma once

#include <cmath>
#include <memory>
#include <type_traits>

namespace swc::sundials {

struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixFree {
  void operator()(SUNMatrix a) const { SUNMatDestroy(a); }
};
struct LinearSolverFree {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree>;
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixFree>;
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverFree>;
using CvodeMemory = std::unique_ptr<void, CvodeFree>;

/// True when the n values at p are all finite.
inline bool all_finite(const double* p, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(p[k])) return false;
  return true;
}

}  // namespace swc::sundials
