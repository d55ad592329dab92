// lib/src/integrate/sundials_handles.h (private) — RAII owners of the SUNDIALS handles that the
// CVODES event loop (cvodes_event_loop.cc) creates, each freed with the matching SUNDIALS call,
// and the one helper through which every SUNDIALS return code is checked (check_flag: throws
// swc::InternalError naming the function and the flag). Include only from .cc files that already
// include the SUNDIALS headers (cvodes/cvodes.h, cvodes/cvodes_ls.h, nvector/nvector_serial.h).
#pragma once

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include "swc/core/error.h"

namespace swc::sundials {

/// Which SUNDIALS module defines a return code (they name their codes differently).
enum class FlagSource { Cvode, CvodeLinearSolver, Other };

inline std::string flag_name(int flag, FlagSource source) {
  if (source == FlagSource::Other) return "flag " + std::to_string(flag);
  char* p =
      source == FlagSource::Cvode ? CVodeGetReturnFlagName(flag) : CVodeGetLinReturnFlagName(flag);
  std::string s = p != nullptr ? p : "flag " + std::to_string(flag);
  std::free(p);  // CVODES allocates the name with malloc
  return s;
}

/// Throws swc::InternalError naming the function and the flag unless flag reports success.
inline void check_flag(int flag, const char* function, FlagSource source = FlagSource::Cvode) {
  if (flag >= 0) return;
  throw InternalError(std::string("SUNDIALS ") + function + " failed: " + flag_name(flag, source) +
                      " (" + std::to_string(flag) + ")");
}

/// Throws swc::InternalError if a SUNDIALS constructor returned NULL.
template <class P>
P check_created(P p, const char* function) {
  if (p == nullptr) throw InternalError(std::string("SUNDIALS ") + function + " returned NULL");
  return p;
}

class Context {
 public:
  Context() {
    check_flag(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create", FlagSource::Other);
  }
  ~Context() { SUNContext_Free(&ctx_); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixFree {
  void operator()(SUNMatrix a) const { SUNMatDestroy(a); }
};
struct LinearSolverFree {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverFree {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree>;
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixFree>;
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverFree>;
using NonlinearSolver =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverFree>;
using CvodeMemory = std::unique_ptr<void, CvodeFree>;

/// An array of n N_Vectors cloned from `like` (N_VCloneVectorArray / N_VDestroyVectorArray).
class VectorArray {
 public:
  VectorArray(int n, N_Vector like)
      : n_(n), v_(check_created(N_VCloneVectorArray(n, like), "N_VCloneVectorArray")) {}
  ~VectorArray() { N_VDestroyVectorArray(v_, n_); }
  VectorArray(const VectorArray&) = delete;
  VectorArray& operator=(const VectorArray&) = delete;
  N_Vector* get() const { return v_; }
  double* col(int j) const { return N_VGetArrayPointer(v_[j]); }

 private:
  int n_;
  N_Vector* v_;
};

/// True when the n values at p are all finite.
inline bool all_finite(const double* p, int n) {
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(p[k])) return false;
  return true;
}

}  // namespace swc::sundials
