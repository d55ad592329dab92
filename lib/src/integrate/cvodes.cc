// The CVODES backend of swc/integrate/cvodes.h. SUNDIALS stays inside this file: its handles are
// owned by small RAII types, every set-up call goes through check_flag, and the outcome of each
// CVode() call is mapped to a Termination.
#include "swc/integrate/cvodes.h"

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "sundials_handles.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/integrate/zeno_accumulation.h"

namespace swc::cvodes_detail {
namespace {

constexpr double kUround = std::numeric_limits<double>::epsilon();

// ---------------------------------------------------------------------------------------------
// Return codes and handles

/// Which SUNDIALS module defines a return code (they name their codes differently).
enum class FlagSource { Cvode, CvodeLinearSolver, Other };

std::string flag_name(int flag, FlagSource source) {
  if (source == FlagSource::Other) return "flag " + std::to_string(flag);
  char* p =
      source == FlagSource::Cvode ? CVodeGetReturnFlagName(flag) : CVodeGetLinReturnFlagName(flag);
  std::string s = p != nullptr ? p : "flag " + std::to_string(flag);
  std::free(p);  // CVODES allocates the name with malloc
  return s;
}

/// Throws swc::InternalError naming the function and the flag unless flag reports success.
void check_flag(int flag, const char* function, FlagSource source = FlagSource::Cvode) {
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

using sundials::all_finite;
using sundials::CvodeMemory;
using sundials::LinearSolver;
using sundials::Matrix;
using sundials::Vector;

std::string at(double t) {
  return "t = " + format_double(t);
}

// ---------------------------------------------------------------------------------------------
// Callbacks: CVODES calls these with user_data = Callbacks*. No exception crosses into C.

struct Callbacks {
  const ErasedSystem* sys = nullptr;
  std::exception_ptr error;  ///< an exception thrown by the system, rethrown after CVode()
  std::string non_finite;    ///< where f, J or g first became non-finite, if they did
  std::string last_error;    ///< CVODES' last error message
  bool h_underflow = false;  ///< CVODES warned that t + h == t

  void note_non_finite(const char* what, double t) {
    if (non_finite.empty()) non_finite = std::string(what) + " is not finite at " + at(t);
  }
};

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto& cb = *static_cast<Callbacks*>(user_data);
  double* f = N_VGetArrayPointer(ydot);
  try {
    cb.sys->rhs(t, N_VGetArrayPointer(y), f);
  } catch (...) {
    cb.error = std::current_exception();
    return -1;
  }
  if (!all_finite(f, cb.sys->dim)) {
    cb.note_non_finite("the right-hand side f(t, x)", t);
    return 1;  // recoverable: CVODES retries with a smaller step
  }
  return 0;
}

int jacobian_callback(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
                      N_Vector, N_Vector, N_Vector) {
  auto& cb = *static_cast<Callbacks*>(user_data);
  double* j = SUNDenseMatrix_Data(jac);  // column-major, leading dimension n
  try {
    cb.sys->jacobian(t, N_VGetArrayPointer(y), j);
  } catch (...) {
    cb.error = std::current_exception();
    return -1;
  }
  if (!all_finite(j, cb.sys->dim * cb.sys->dim)) {
    cb.note_non_finite("the Jacobian df/dx", t);
    return 1;
  }
  return 0;
}

int guards_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
  auto& cb = *static_cast<Callbacks*>(user_data);
  try {
    cb.sys->guards(t, N_VGetArrayPointer(y), g);
  } catch (...) {
    cb.error = std::current_exception();
    return -1;
  }
  if (!all_finite(g, cb.sys->num_guards())) {
    cb.note_non_finite("a guard value", t);
    return 1;  // any nonzero value stops CVODES with CV_RTFUNC_FAIL
  }
  return 0;
}

void error_callback(int code, const char* module, const char* function, char* msg,
                    void* user_data) {
  auto& cb = *static_cast<Callbacks*>(user_data);
  if (code == CV_WARNING) {
    if (std::strstr(msg, "t + h = t") != nullptr) cb.h_underflow = true;
    return;
  }
  cb.last_error = std::string(module) + " " + function + ": " + msg;
}

// ---------------------------------------------------------------------------------------------
// One run

class Run {
 public:
  Run(const ErasedSystem& sys, const IntegratorOptions& opt, const ZenoRule& zeno)
      : sys_(sys), opt_(opt), zeno_(zeno), n_(sys.dim), m_(sys.num_guards()) {
    cb_.sys = &sys_;
  }

  RunResult execute(double t0, const double* x0);

 private:
  enum class Next { Continue, Stop };

  void set_up(double t0, const std::vector<double>& x0);
  void restart(double t, const std::vector<double>& x);
  void collect_counters();
  long total_steps() const;

  void interpolate(double t, std::vector<double>& x);
  double guard_value(int i, double t);
  double refine(int i, double t_hi, std::vector<double>& x_hi);
  int pick_simultaneous(const std::vector<int>& found, double t, const std::vector<double>& x);

  void record(double t, const std::vector<double>& x);
  void sample_until(double t, bool inclusive);
  Next fire(int i, double t, const std::vector<double>& x_minus, std::vector<double>& x_plus);
  void finish(Termination why, double t, const std::vector<double>& x, std::string message);
  void fail(int flag, double t, const std::vector<double>& x);

  const ErasedSystem& sys_;
  const IntegratorOptions& opt_;
  const ZenoRule& zeno_;
  const int n_, m_;
  events::AccumulationDetector accumulation_{n_};  // rule 5

  // Declaration order is destruction order in reverse: CVODES memory goes first, the context last.
  Context ctx_;
  Vector y_, work_;
  Matrix a_;
  LinearSolver ls_;
  CvodeMemory mem_;
  Callbacks cb_;

  RunResult r_;
  bool done_ = false;
  int num_events_ = 0;
  long steps_ = 0, rejected_ = 0, rhs_evals_ = 0;  // of the finished segments
  double t0_ = 0.0;
  long next_sample_ = 0;  // index k of the next output sample t0 + k output_dt
};

void Run::set_up(double t0, const std::vector<double>& x0) {
  y_.reset(check_created(N_VNew_Serial(n_, ctx_.get()), "N_VNew_Serial"));
  work_.reset(check_created(N_VNew_Serial(n_, ctx_.get()), "N_VNew_Serial"));
  std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(y_.get()));
  a_.reset(check_created(SUNDenseMatrix(n_, n_, ctx_.get()), "SUNDenseMatrix"));
  ls_.reset(check_created(SUNLinSol_Dense(y_.get(), a_.get(), ctx_.get()), "SUNLinSol_Dense"));
  mem_.reset(check_created(CVodeCreate(CV_BDF, ctx_.get()), "CVodeCreate"));
  void* mem = mem_.get();
  check_flag(CVodeSetErrHandlerFn(mem, error_callback, &cb_), "CVodeSetErrHandlerFn");
  check_flag(CVodeInit(mem, rhs_callback, t0, y_.get()), "CVodeInit");
  check_flag(CVodeSetUserData(mem, &cb_), "CVodeSetUserData");
  check_flag(CVodeSStolerances(mem, opt_.rtol, opt_.atol), "CVodeSStolerances");
  check_flag(CVodeSetLinearSolver(mem, ls_.get(), a_.get()), "CVodeSetLinearSolver",
             FlagSource::CvodeLinearSolver);
  if (sys_.jacobian)
    check_flag(CVodeSetJacFn(mem, jacobian_callback), "CVodeSetJacFn",
               FlagSource::CvodeLinearSolver);
  check_flag(CVodeSetMaxNumSteps(mem, opt_.max_steps), "CVodeSetMaxNumSteps");
  if (opt_.h_max > 0.0) check_flag(CVodeSetMaxStep(mem, opt_.h_max), "CVodeSetMaxStep");
  if (opt_.h_initial > 0.0) check_flag(CVodeSetInitStep(mem, opt_.h_initial), "CVodeSetInitStep");
  check_flag(CVodeSetMinStep(mem, opt_.h_min * std::max(1.0, std::abs(t0))), "CVodeSetMinStep");
  check_flag(CVodeSetStopTime(mem, opt_.t_end), "CVodeSetStopTime");
  if (m_ > 0) {
    check_flag(CVodeRootInit(mem, m_, guards_callback), "CVodeRootInit");
    std::vector<int> dir(m_);
    for (int i = 0; i < m_; ++i) {
      const Direction d = sys_.specs[i].direction;
      dir[i] = d == Direction::Rising ? 1 : d == Direction::Falling ? -1 : 0;
    }
    check_flag(CVodeSetRootDirection(mem, dir.data()), "CVodeSetRootDirection");
    check_flag(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }
}

void Run::restart(double t, const std::vector<double>& x) {
  collect_counters();
  void* mem = mem_.get();
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(y_.get()));
  check_flag(CVodeSetInitStep(mem, 0.0), "CVodeSetInitStep");  // h_initial is for t0 only
  check_flag(CVodeSetMinStep(mem, opt_.h_min * std::max(1.0, std::abs(t))), "CVodeSetMinStep");
  check_flag(CVodeReInit(mem, t, y_.get()), "CVodeReInit");
  check_flag(CVodeSetStopTime(mem, opt_.t_end), "CVodeSetStopTime");
}

// CVodeReInit zeroes CVODES' counters, so each segment's counts are added here before it.
void Run::collect_counters() {
  void* mem = mem_.get();
  long nst = 0, nfe = 0, netf = 0, nsf = 0, nfels = 0;
  check_flag(CVodeGetNumSteps(mem, &nst), "CVodeGetNumSteps");
  check_flag(CVodeGetNumRhsEvals(mem, &nfe), "CVodeGetNumRhsEvals");
  check_flag(CVodeGetNumErrTestFails(mem, &netf), "CVodeGetNumErrTestFails");
  check_flag(CVodeGetNumStepSolveFails(mem, &nsf), "CVodeGetNumStepSolveFails");
  check_flag(CVodeGetNumLinRhsEvals(mem, &nfels), "CVodeGetNumLinRhsEvals",
             FlagSource::CvodeLinearSolver);
  steps_ += nst;
  rejected_ += netf + nsf;
  rhs_evals_ += nfe + nfels;
}

long Run::total_steps() const {
  long nst = 0;
  check_flag(CVodeGetNumSteps(mem_.get(), &nst), "CVodeGetNumSteps");
  return steps_ + nst;
}

/// x(t) on the interpolant of the last step, t in [t_n - h_u, t_n].
void Run::interpolate(double t, std::vector<double>& x) {
  check_flag(CVodeGetDky(mem_.get(), t, 0, work_.get()), "CVodeGetDky");
  const double* p = N_VGetArrayPointer(work_.get());
  x.assign(p, p + n_);
}

double Run::guard_value(int i, double t) {
  std::vector<double> x, g(m_);
  interpolate(t, x);
  sys_.guards(t, x.data(), g.data());
  return g[i];
}

/// Narrows CVODES' root bracket (t_hi - ttol, t_hi] for guard i to event_time_tol by bisection
/// on the interpolant; the crossing test is events::crosses. Returns the new right end and the
/// state there in x_hi (left unchanged when CVODES' bracket is already narrow enough).
double Run::refine(int i, double t_hi, std::vector<double>& x_hi) {
  void* mem = mem_.get();
  double tn = 0.0, hcur = 0.0, hlast = 0.0;
  check_flag(CVodeGetCurrentTime(mem, &tn), "CVodeGetCurrentTime");
  check_flag(CVodeGetCurrentStep(mem, &hcur), "CVodeGetCurrentStep");
  check_flag(CVodeGetLastStep(mem, &hlast), "CVodeGetLastStep");
  const double ttol = 100.0 * kUround * (std::abs(tn) + std::max(std::abs(hcur), std::abs(hlast)));
  if (ttol <= opt_.event_time_tol) return t_hi;

  const Direction d = sys_.specs[i].direction;
  const double t_first = tn - std::abs(hlast);  // the interpolant's range is [t_first, tn]
  const double g_hi = guard_value(i, t_hi);
  double width = ttol;
  double t_lo = std::max(t_hi - width, t_first);
  double g_lo = guard_value(i, t_lo);
  while (!events::crosses(d, g_lo, g_hi) && t_lo > t_first) {
    width *= 2.0;
    t_lo = std::max(t_hi - width, t_first);
    g_lo = guard_value(i, t_lo);
  }
  if (!events::crosses(d, g_lo, g_hi)) return t_hi;  // no bracket on the interpolant: keep CVODES'
  while (t_hi - t_lo > opt_.event_time_tol) {
    const double mid = 0.5 * (t_lo + t_hi);
    if (mid <= t_lo || mid >= t_hi) break;  // one ulp wide
    const double g_mid = guard_value(i, mid);
    if (events::crosses(d, g_lo, g_mid)) {
      t_hi = mid;
    } else {
      t_lo = mid;
      g_lo = g_mid;
    }
  }
  interpolate(t_hi, x_hi);
  return t_hi;
}

/// Rule 3 among guards CVODES reported in the same bracket: the admissible ones; a terminal
/// guard before a reset guard, then the smallest index. -1 when none is admissible.
int Run::pick_simultaneous(const std::vector<int>& found, double t, const std::vector<double>& x) {
  int best = -1;
  for (int i = 0; i < m_; ++i) {
    if (found[i] == 0 || !sys_.admissible(i, t, x.data())) continue;
    const bool terminal = sys_.specs[i].action == GuardAction::Terminate;
    if (best < 0 || (terminal && sys_.specs[best].action != GuardAction::Terminate)) best = i;
  }
  return best;
}

void Run::record(double t, const std::vector<double>& x) {
  if (!opt_.record_trajectory) return;
  r_.t.push_back(t);
  r_.x.insert(r_.x.end(), x.begin(), x.end());
}

/// Records the output samples t0 + k output_dt up to t (inclusive or not) from the interpolant.
void Run::sample_until(double t, bool inclusive) {
  if (!opt_.record_trajectory || opt_.output_dt <= 0.0) return;
  std::vector<double> x;
  for (;; ++next_sample_) {
    const double ts = t0_ + static_cast<double>(next_sample_) * opt_.output_dt;
    if (ts > t || (!inclusive && ts == t)) break;
    interpolate(ts, x);
    record(ts, x);
  }
}

Run::Next Run::fire(int i, double t, const std::vector<double>& x_minus,
                    std::vector<double>& x_plus) {
  const GuardSpec& g = sys_.specs[i];
  if (num_events_ >= opt_.max_events) {
    finish(Termination::MaxEvents, t, x_minus,
           "max_events = " + std::to_string(opt_.max_events) + " used up: guard '" + g.name +
               "' would fire again at " + at(t));
    return Next::Stop;
  }
  if (g.action == GuardAction::Terminate) {
    if (opt_.record_events) r_.events.push_back({t, i, x_minus, x_minus});
    record(t, x_minus);
    finish(g.termination, t, x_minus, "guard '" + g.name + "' fired at " + at(t));
    return Next::Stop;
  }
  x_plus.resize(n_);
  sys_.reset(i, t, x_minus.data(), x_plus.data());
  if (!all_finite(x_plus.data(), n_)) {
    finish(Termination::NonFiniteState, t, x_minus,
           "the reset of guard '" + g.name + "' gave a non-finite state at " + at(t));
    return Next::Stop;
  }
  ++num_events_;
  if (opt_.record_events) r_.events.push_back({t, i, x_minus, x_plus});
  record(t, x_minus);
  record(t, x_plus);
  if (accumulation_.push(t, x_plus.data(), opt_)) {
    r_.accumulation_time = accumulation_.time();
    r_.accumulation_ratio = accumulation_.ratio();
    r_.accumulation_state = accumulation_.state();
    finish(Termination::StoppedAtLimitSet, t, x_plus,
           "the events accumulate (rule 5): interval ratio " +
               format_double(accumulation_.ratio()) +
               ", accumulation at t_inf = " + format_double(accumulation_.time()) + " s, " +
               format_double(accumulation_.remaining()) + " s after the last event (guard '" +
               g.name + "') at " + at(t));
    return Next::Stop;
  }
  if (zeno_(t, i)) {
    finish(Termination::Zeno, t, x_plus,
           std::to_string(opt_.zeno_events) +
               " events within zeno_window = " + format_double(opt_.zeno_window) +
               " s, the last (guard '" + g.name + "') at " + at(t));
    return Next::Stop;
  }
  return Next::Continue;
}

void Run::finish(Termination why, double t, const std::vector<double>& x, std::string message) {
  r_.termination = why;
  r_.message = std::move(message);
  r_.t_final = t;
  r_.x_final = x;
  done_ = true;
}

/// Maps a failed CVode() call to a termination at the last accepted state (t, x).
void Run::fail(int flag, double t, const std::vector<double>& x) {
  double hcur = 0.0, hmin = opt_.h_min * std::max(1.0, std::abs(t));
  check_flag(CVodeGetCurrentStep(mem_.get(), &hcur), "CVodeGetCurrentStep");
  const std::string name = flag_name(flag, FlagSource::Cvode);
  std::string detail = cb_.last_error.empty() ? "" : " (" + cb_.last_error + ")";
  Termination why = Termination::SolverFailure;
  std::string what = "CVODES failed with " + name;
  if (!cb_.non_finite.empty() &&
      (flag == CV_FIRST_RHSFUNC_ERR || flag == CV_REPTD_RHSFUNC_ERR ||
       flag == CV_UNREC_RHSFUNC_ERR || flag == CV_RHSFUNC_FAIL || flag == CV_RTFUNC_FAIL ||
       flag == CV_CONV_FAILURE || flag == CV_LSETUP_FAIL || flag == CV_ERR_FAILURE)) {
    why = Termination::NonFiniteState;
    what = cb_.non_finite + "; CVODES stopped with " + name;
  } else if (flag == CV_TOO_MUCH_WORK) {
    why = Termination::MaxSteps;
  } else if ((flag == CV_ERR_FAILURE || flag == CV_CONV_FAILURE) &&
             (cb_.h_underflow || std::abs(hcur) <= hmin * (1.0 + 1e-8))) {
    why = Termination::StepSizeUnderflow;
    what =
        "the step size fell to h_min = " + format_double(hmin) + " s; CVODES failed with " + name;
  }
  finish(why, t, x, what + " after " + at(t) + detail);
}

RunResult Run::execute(double t0, const double* x0_ptr) {
  std::vector<double> x(x0_ptr, x0_ptr + n_), x_next, xm;
  double t = t0;
  t0_ = t0;
  record(t, x);
  next_sample_ = 1;
  set_up(t, x);
  std::vector<int> found(std::max(m_, 1));
  bool initialised_at_x = true;  // CVODES holds (t, x) as its initial state
  const double t_end = opt_.t_end;

  int just_fired = -1;  // the guard whose reset produced x (excluded from rule 2)
  while (!done_) {
    // Rule 2: a guard that fires at once at the segment start.
    if (const int i = sys_.segment_start(t, x.data(), just_fired); i >= 0) {
      if (fire(i, t, x, x_next) == Next::Stop) break;
      just_fired = i;
      x.swap(x_next);
      initialised_at_x = false;
      continue;
    }
    if (t_end - t <= 4.0 * kUround * std::max(1.0, std::abs(t_end))) {  // an event at t_end
      finish(Termination::ReachedTEnd, t, x, "reached t_end = " + format_double(t_end));
      break;
    }
    if (!initialised_at_x) restart(t, x);
    initialised_at_x = true;

    // Integrate the segment step by step until an accepted event or the end.
    while (!done_) {
      double tret = t;
      const int flag = CVode(mem_.get(), t_end, y_.get(), &tret, CV_ONE_STEP);
      if (cb_.error) std::rethrow_exception(cb_.error);
      if (flag < 0) {
        fail(flag, t, x);
        break;
      }
      cb_.non_finite.clear();  // a step retried after a non-finite f has since succeeded
      cb_.h_underflow = false;
      const double* yp = N_VGetArrayPointer(y_.get());
      if (!all_finite(yp, n_)) {
        finish(Termination::NonFiniteState, t, x, "the state became non-finite after " + at(t));
        break;
      }
      if (flag == CV_ROOT_RETURN) {
        check_flag(CVodeGetRootInfo(mem_.get(), found.data()), "CVodeGetRootInfo");
        xm.assign(yp, yp + n_);
        const int i = pick_simultaneous(found, tret, xm);
        if (i < 0) continue;  // inadmissible crossings are skipped (rule 1)
        const double te = refine(i, tret, xm);
        sample_until(te, false);
        if (fire(i, te, xm, x_next) == Next::Stop) break;
        just_fired = i;
        t = te;
        x.swap(x_next);
        initialised_at_x = false;
        break;  // re-initialise at the event
      }
      t = tret;
      x.assign(yp, yp + n_);
      const bool at_end = flag == CV_TSTOP_RETURN || t >= t_end;
      sample_until(t, true);
      if (opt_.output_dt == 0.0 || (at_end && (r_.t.empty() || r_.t.back() != t))) record(t, x);
      if (at_end) {
        finish(Termination::ReachedTEnd, t, x, "reached t_end = " + format_double(t_end));
      } else if (total_steps() >= opt_.max_steps) {
        finish(Termination::MaxSteps, t, x,
               "max_steps = " + std::to_string(opt_.max_steps) + " used up at " + at(t));
      }
    }
  }
  collect_counters();
  r_.steps = steps_;
  r_.rejected_steps = rejected_;
  r_.rhs_evaluations = rhs_evals_;
  return std::move(r_);
}

}  // namespace

RunResult run(const ErasedSystem& sys, double t0, const double* x0, const IntegratorOptions& opt,
              const ZenoRule& zeno) {
  opt.validate();
  require_finite("t0", t0);
  require(opt.t_end > t0, "t_end", opt.t_end, "t_end > t0 = " + format_double(t0));
  const double h_min = opt.h_min * std::max(1.0, std::abs(t0));
  require(opt.h_max == 0.0 || opt.h_max >= h_min, "h_max", opt.h_max,
          "0 (unbounded) or h_max >= h_min max(1, |t0|) = " + format_double(h_min) + " [s]");
  for (int k = 0; k < sys.dim; ++k) require_finite("x0[" + std::to_string(k) + "]", x0[k]);
  SWC_CHECK(sys.dim > 0 && sys.rhs && sys.guards && sys.admissible && sys.reset &&
                sys.segment_start && zeno,
            "incomplete ErasedSystem");
  Run r(sys, opt, zeno);
  return r.execute(t0, x0);
}

}  // namespace swc::cvodes_detail
