// The CVODES event loop (cvodes_event_loop.h) and the hybrid-run backend of swc/integrate/cvodes.h
// built on it. SUNDIALS stays inside this file: its handles are owned by RAII types
// (sundials_handles.h), every SUNDIALS call goes through check_flag, and the outcome of each
// CVode() call is mapped to a Termination.
#include "cvodes_event_loop.h"

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sundials_handles.h"
#include "swc/core/error.h"
#include "swc/core/validate.h"
#include "swc/integrate/event_application.h"
#include "swc/integrate/event_rules.h"
#include "swc/integrate/event_search.h"
#include "swc/integrate/step_block.h"  // kGuardSubintervals

namespace swc::cvodes_detail {
namespace {

constexpr double kUround = std::numeric_limits<double>::epsilon();
constexpr int kSubintervals = dop853::kGuardSubintervals;  // guard samples per step, as DOP853

using sundials::all_finite;
using sundials::check_created;
using sundials::check_flag;
using sundials::Context;
using sundials::CvodeMemory;
using sundials::flag_name;
using sundials::FlagSource;
using sundials::LinearSolver;
using sundials::Matrix;
using sundials::NonlinearSolver;
using sundials::Vector;
using sundials::VectorArray;

using events::at_time;

// ---------------------------------------------------------------------------------------------
// Callbacks: CVODES calls these with user_data = Callbacks*. No exception crosses into C.

struct Callbacks {
  const ErasedSystem* sys = nullptr;
  std::exception_ptr error;  ///< an exception thrown by the system, rethrown after CVode()
  std::string non_finite;    ///< where f, J or the sensitivity rhs first became non-finite
  std::string last_error;    ///< CVODES' last error message
  bool h_underflow = false;  ///< CVODES warned that t + h == t
  std::vector<double> jac;   ///< n x n scratch for the sensitivity right-hand side

  void note_non_finite(const char* what, double t) {
    if (non_finite.empty()) non_finite = std::string(what) + " is not finite at " + at_time(t);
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

/// dS_j/dt = Df(t, x) S_j for every column j (CVodeSensInit: all columns in one call).
int sens_callback(int ns, sunrealtype t, N_Vector y, N_Vector /*ydot*/, N_Vector* yS,
                  N_Vector* ySdot, void* user_data, N_Vector, N_Vector) {
  auto& cb = *static_cast<Callbacks*>(user_data);
  const int n = cb.sys->dim;
  try {
    cb.sys->jacobian(t, N_VGetArrayPointer(y), cb.jac.data());
  } catch (...) {
    cb.error = std::current_exception();
    return -1;
  }
  for (int j = 0; j < ns; ++j) {
    const double* s = N_VGetArrayPointer(yS[j]);
    double* o = N_VGetArrayPointer(ySdot[j]);
    for (int r = 0; r < n; ++r) o[r] = 0.0;
    for (int c = 0; c < n; ++c)
      for (int r = 0; r < n; ++r) o[r] += cb.jac[r + n * c] * s[c];
    if (!all_finite(o, n)) {
      cb.note_non_finite("the sensitivity right-hand side Df S", t);
      return 1;
    }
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
// One loop

class Loop {
 public:
  Loop(const ErasedSystem& sys, const IntegratorOptions& opt, const LoopOptions& lo)
      : sys_(sys), opt_(opt), lo_(lo), n_(sys.dim), m_(sys.num_guards()) {
    cb_.sys = &sys_;
    cb_.jac.assign(static_cast<std::size_t>(n_) * n_, 0.0);
  }

  LoopResult execute(double t0, const double* x0);

 private:
  using Vec = std::vector<double>;
  using Found = events::Candidate<Vec>;
  struct StepView;
  struct Apply;

  void set_up(double t0);
  void restart(double t);
  void segment_counts(long& steps, long& rejected, long& rhs, long& sens_rhs) const;
  void collect_counters();
  long attempts() const;

  void interpolate(double t, Vec& x);
  void sensitivity_at(double t, Vec& s);
  void start_sides();
  std::optional<Found> find_event(double ta, double tb, const double* yb, const Vec& gb);

  void record(double t, const Vec& x);
  void sample_until(double t, bool inclusive);
  bool event_sensitivity(int i, double t, const Vec& xm, const Vec& sm, Vec& e, Vec& tau);
  bool fire(int i, double t, const Vec& xm, const Vec& sm, bool at_start);
  void finish(Termination why, double t, const Vec& x, const Vec& s, std::string message);
  void fail(int flag);

  const ErasedSystem& sys_;
  const IntegratorOptions& opt_;
  const LoopOptions& lo_;
  const int n_, m_;
  events::EventBook book_{n_};  // applied resets, rules 4 and 5 (event_application.h)

  // Declaration order is destruction order in reverse: CVODES memory goes first, the context last.
  Context ctx_;
  Vector y_, work_;
  std::unique_ptr<VectorArray> yS_, workS_;
  Matrix a_;
  LinearSolver ls_;
  NonlinearSolver nls_;  // fixed-point iteration only (Newton is CVODES' own default)
  CvodeMemory mem_;
  Callbacks cb_;

  LoopResult r_;
  bool done_ = false;
  long steps_ = 0, rejected_ = 0, rhs_evals_ = 0, sens_evals_ = 0;  // of finished segments
  double t0_ = 0.0;
  long next_sample_ = 1;  // index k of the next output sample t0 + k output_dt

  double t_ = 0.0;  // the current point: segment start or the end of the last accepted step
  Vec x_, s_;       // x(t_), and S(t_) (n x n) when sensitivities are on
  Vec reset_tau_;   // dt*/dx0 of the last applied reset (empty before the first)
  Vec g_;           // the guards at (t_, x_)
  events::StartSides<std::vector<signed char>> sides_;  // rule 2's sides (event_search.h)
};

void Loop::set_up(double t0) {
  y_.reset(check_created(N_VNew_Serial(n_, ctx_.get()), "N_VNew_Serial"));
  work_.reset(check_created(N_VNew_Serial(n_, ctx_.get()), "N_VNew_Serial"));
  std::copy(x_.begin(), x_.end(), N_VGetArrayPointer(y_.get()));
  const bool newton = lo_.iteration == CvodesIteration::Newton;
  if (newton) {
    a_.reset(check_created(SUNDenseMatrix(n_, n_, ctx_.get()), "SUNDenseMatrix"));
    ls_.reset(check_created(SUNLinSol_Dense(y_.get(), a_.get(), ctx_.get()), "SUNLinSol_Dense"));
  } else {
    nls_.reset(
        check_created(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_.get()), "SUNNonlinSol_FixedPoint"));
  }
  const int lmm = lo_.method == CvodesMethod::Bdf ? CV_BDF : CV_ADAMS;
  mem_.reset(check_created(CVodeCreate(lmm, ctx_.get()), "CVodeCreate"));
  void* mem = mem_.get();
  check_flag(CVodeSetErrHandlerFn(mem, error_callback, &cb_), "CVodeSetErrHandlerFn");
  check_flag(CVodeInit(mem, rhs_callback, t0, y_.get()), "CVodeInit");
  check_flag(CVodeSetUserData(mem, &cb_), "CVodeSetUserData");
  check_flag(CVodeSStolerances(mem, opt_.rtol, opt_.atol), "CVodeSStolerances");
  if (newton) {
    check_flag(CVodeSetLinearSolver(mem, ls_.get(), a_.get()), "CVodeSetLinearSolver",
               FlagSource::CvodeLinearSolver);
    if (sys_.jacobian)
      check_flag(CVodeSetJacFn(mem, jacobian_callback), "CVodeSetJacFn",
                 FlagSource::CvodeLinearSolver);
  } else {
    check_flag(CVodeSetNonlinearSolver(mem, nls_.get()), "CVodeSetNonlinearSolver");
  }
  check_flag(CVodeSetMaxNumSteps(mem, opt_.max_steps), "CVodeSetMaxNumSteps");
  if (opt_.h_max > 0.0) check_flag(CVodeSetMaxStep(mem, opt_.h_max), "CVodeSetMaxStep");
  if (opt_.h_initial > 0.0) check_flag(CVodeSetInitStep(mem, opt_.h_initial), "CVodeSetInitStep");
  check_flag(CVodeSetStopTime(mem, opt_.t_end), "CVodeSetStopTime");
  if (lo_.sensitivities) {
    yS_ = std::make_unique<VectorArray>(n_, y_.get());
    workS_ = std::make_unique<VectorArray>(n_, y_.get());
    for (int j = 0; j < n_; ++j) std::copy_n(s_.data() + j * n_, n_, yS_->col(j));
    check_flag(CVodeSensInit(mem, n_, CV_STAGGERED, sens_callback, yS_->get()), "CVodeSensInit");
    check_flag(CVodeSensEEtolerances(mem), "CVodeSensEEtolerances");
    check_flag(CVodeSetSensErrCon(mem, SUNTRUE), "CVodeSetSensErrCon");
  }
}

/// Re-initialises CVODES at (t, x_, s_) after an event (the stop/modify/re-init pattern).
void Loop::restart(double t) {
  collect_counters();
  void* mem = mem_.get();
  std::copy(x_.begin(), x_.end(), N_VGetArrayPointer(y_.get()));
  check_flag(CVodeSetInitStep(mem, 0.0), "CVodeSetInitStep");  // h_initial is for t0 only
  check_flag(CVodeReInit(mem, t, y_.get()), "CVodeReInit");
  if (lo_.sensitivities) {
    for (int j = 0; j < n_; ++j) std::copy_n(s_.data() + j * n_, n_, yS_->col(j));
    check_flag(CVodeSensReInit(mem, CV_STAGGERED, yS_->get()), "CVodeSensReInit");
  }
  check_flag(CVodeSetStopTime(mem, opt_.t_end), "CVodeSetStopTime");
}

/// The current segment's counters (CVodeReInit zeroes CVODES' own).
void Loop::segment_counts(long& steps, long& rejected, long& rhs, long& sens_rhs) const {
  void* mem = mem_.get();
  long nst = 0, nfe = 0, netf = 0, nsf = 0, nfels = 0;
  check_flag(CVodeGetNumSteps(mem, &nst), "CVodeGetNumSteps");
  check_flag(CVodeGetNumRhsEvals(mem, &nfe), "CVodeGetNumRhsEvals");
  check_flag(CVodeGetNumErrTestFails(mem, &netf), "CVodeGetNumErrTestFails");
  check_flag(CVodeGetNumStepSolveFails(mem, &nsf), "CVodeGetNumStepSolveFails");
  if (lo_.iteration == CvodesIteration::Newton)  // no linear solver under fixed-point iteration
    check_flag(CVodeGetNumLinRhsEvals(mem, &nfels), "CVodeGetNumLinRhsEvals",
               FlagSource::CvodeLinearSolver);
  steps = nst;
  rejected = netf + nsf;
  rhs = nfe + nfels;
  sens_rhs = 0;
  if (lo_.sensitivities) {
    long nfse = 0, netfs = 0, nsfs = 0;
    check_flag(CVodeGetSensNumRhsEvals(mem, &nfse), "CVodeGetSensNumRhsEvals");
    check_flag(CVodeGetSensNumErrTestFails(mem, &netfs), "CVodeGetSensNumErrTestFails");
    check_flag(CVodeGetNumStepSensSolveFails(mem, &nsfs), "CVodeGetNumStepSensSolveFails");
    rejected += netfs + nsfs;
    sens_rhs = nfse;
  }
}

void Loop::collect_counters() {
  long st = 0, rj = 0, rhs = 0, srhs = 0;
  segment_counts(st, rj, rhs, srhs);
  steps_ += st;
  rejected_ += rj;
  rhs_evals_ += rhs;
  sens_evals_ += srhs;
}

/// Accepted + rejected steps over the whole run (the max_steps budget, as DOP853 counts it).
long Loop::attempts() const {
  long st = 0, rj = 0, rhs = 0, srhs = 0;
  segment_counts(st, rj, rhs, srhs);
  return steps_ + rejected_ + st + rj;
}

/// x(t) on the interpolant of the last step, t in [t_n - h_u, t_n].
void Loop::interpolate(double t, Vec& x) {
  check_flag(CVodeGetDky(mem_.get(), t, 0, work_.get()), "CVodeGetDky");
  const double* p = N_VGetArrayPointer(work_.get());
  x.assign(p, p + n_);
}

/// S(t) on the interpolant of the last step.
void Loop::sensitivity_at(double t, Vec& s) {
  check_flag(CVodeGetSensDky(mem_.get(), t, 0, workS_->get()), "CVodeGetSensDky");
  s.resize(static_cast<std::size_t>(n_) * n_);
  for (int j = 0; j < n_; ++j) std::copy_n(workS_->col(j), n_, s.data() + j * n_);
}

/// Rule 2's sides at a segment start (event_search.h, StartSides).
void Loop::start_sides() {
  g_.assign(std::max(m_, 1), 0.0);
  if (m_ > 0) sys_.guards(t_, x_.data(), g_.data());
  sides_.mark(m_, g_.data(), [&] {
    Vec rate(m_);
    sys_.guard_rates(t_, x_.data(), rate.data());
    return rate;
  });
}

/// The loop's view of an accepted step for events::earliest_event: the guard samples gs[j] at
/// ts[j] and CVODES' interpolant, the step's end state yb at tb.
struct Loop::StepView {
  Loop& loop;
  const std::vector<Vec>& gs;
  double tb;
  const double* yb;
  std::vector<double> skipped_at;  // times of the inadmissible crossings (rule 1)
  Vec x, g;                        // scratch

  int num_guards() const { return loop.m_; }
  const GuardSpec& spec(int i) const { return loop.sys_.specs[i]; }
  double sample(int j, int i) const { return gs[j][i]; }
  Vec state(double t) {
    Vec xr;
    if (t == tb) {
      xr.assign(yb, yb + loop.n_);
    } else {
      loop.interpolate(t, xr);
    }
    return xr;
  }
  double value(int i, double t) {
    x = state(t);
    g.resize(loop.m_);
    loop.sys_.guards(t, x.data(), g.data());
    return g[i];
  }
  bool admissible(int i, double t, const Vec& xr) const {
    return loop.sys_.admissible(i, t, xr.data());
  }
  void skipped(double t) { skipped_at.push_back(t); }
};

/// The earliest admissible crossing in the accepted step [ta, tb] (event_search.h): guards
/// sampled at ta + j (tb - ta) / M on the interpolant. Inadmissible crossings before it are
/// counted (LoopResult::skipped_crossings).
std::optional<Loop::Found> Loop::find_event(double ta, double tb, const double* yb, const Vec& gb) {
  constexpr int M = kSubintervals;
  std::array<double, M + 1> ts;
  ts[0] = ta;
  for (int j = 1; j < M; ++j) ts[j] = ta + (tb - ta) * (static_cast<double>(j) / M);
  ts[M] = tb;
  std::vector<Vec> gs(M + 1);
  gs[0] = g_;
  gs[M] = gb;
  Vec xs;
  for (int j = 1; j < M; ++j) {
    interpolate(ts[j], xs);
    gs[j].assign(m_, 0.0);
    sys_.guards(ts[j], xs.data(), gs[j].data());
  }
  StepView step{*this, gs, tb, yb, {}, {}, {}};
  std::optional<Found> best = events::earliest_event(ts, opt_.event_time_tol, sides_, step);
  for (const double t : step.skipped_at)
    if (!best || t < best->t) ++r_.skipped_crossings;
  return best;
}

void Loop::record(double t, const Vec& x) {
  if (!opt_.record_trajectory) return;
  r_.t.push_back(t);
  r_.x.insert(r_.x.end(), x.begin(), x.end());
}

/// Records the output samples t0 + k output_dt up to t (inclusive or not) from the interpolant.
void Loop::sample_until(double t, bool inclusive) {
  if (!opt_.record_trajectory || opt_.output_dt <= 0.0) return;
  Vec x;
  for (;; ++next_sample_) {
    const double ts = t0_ + static_cast<double>(next_sample_) * opt_.output_dt;
    if (ts > t || (!inclusive && ts == t)) break;
    interpolate(ts, x);
    record(ts, x);
  }
}

/// tau = dt*/dx0 and E = S- + f(t*, x-) tau at an event of guard i (see the header). False (and
/// sensitivity_ok = false) for a grazing or non-finite event.
bool Loop::event_sensitivity(int i, double t, const Vec& xm, const Vec& sm, Vec& e, Vec& tau) {
  Vec gx(n_), f(n_);
  double gt = 0.0;
  sys_.guard_gradient(i, t, xm.data(), gx.data(), &gt);
  sys_.rhs(t, xm.data(), f.data());
  double gdot = gt, g2 = 0.0, f2 = 0.0;
  for (int k = 0; k < n_; ++k) {
    gdot += gx[k] * f[k];
    g2 += gx[k] * gx[k];
    f2 += f[k] * f[k];
  }
  const double scale = std::sqrt(g2) * std::sqrt(f2) + std::abs(gt);  // events::kGrazingTol
  tau.assign(n_, 0.0);
  for (int c = 0; c < n_; ++c) {
    double v = 0.0;
    for (int k = 0; k < n_; ++k) v += gx[k] * sm[k + n_ * c];
    tau[c] = -v / gdot;
  }
  e = sm;
  for (int c = 0; c < n_; ++c)
    for (int r = 0; r < n_; ++r) e[r + n_ * c] += f[r] * tau[c];
  if (!events::is_transversal(gdot, scale) || !all_finite(e.data(), n_ * n_)) {
    if (r_.sensitivity_ok) {
      r_.sensitivity_ok = false;
      r_.sensitivity_message = "guard '" + sys_.specs[i].name + "' is crossed tangentially at " +
                               at_time(t) + " (dg/dt = " + format_double(gdot) +
                               "): the sensitivity does not exist there";
    }
    return false;
  }
  return true;
}

/// The loop's part of events::apply_event (event_application.h) for one event of guard i at
/// (t, x-), S- = sm (sensitivities only).
struct Loop::Apply {
  Loop& loop;
  int i;
  double t;
  const Vec& xm;
  const Vec& sm;
  bool at_start;
  Vec e, tau, xp;
  bool e_ready = false;

  /// E = dx-(t*(x0))/dx0 and tau = dt*/dx0 (sensitivities only).
  void event_derivatives() {
    if (!loop.lo_.sensitivities || e_ready) return;
    e_ready = true;
    const GuardSpec& g = loop.sys_.specs[i];
    // A constraint that fires at a segment start was not crossed, so no saltation of its own:
    // the run ends at x0 (at t0) or at the state the last reset left, at that reset's time,
    // which moves with x0: E = S+ + f(t, x+) tau_reset, the derivative of R(x-(t*(x0))).
    if (at_start && g.action == GuardAction::Terminate && g.constraint) {
      e = sm;
      if (!loop.reset_tau_.empty()) {
        const int n = loop.n_;
        Vec fp(n);
        loop.sys_.rhs(t, xm.data(), fp.data());
        for (int c = 0; c < n; ++c)
          for (int r = 0; r < n; ++r) e[r + n * c] += fp[r] * loop.reset_tau_[c];
      }
    } else {
      loop.event_sensitivity(i, t, xm, sm, e, tau);
    }
  }
  void end_at_event(Termination why, std::string message) {
    event_derivatives();
    if (loop.opt_.record_events) loop.r_.events.push_back({t, i, xm, xm});
    loop.record(t, xm);
    loop.r_.stop_guard = i;
    loop.r_.stopped_at_start = at_start;
    loop.finish(why, t, xm, e, std::move(message));
  }
  void end_before(Termination why, std::string message) {
    loop.finish(why, t, xm, e_ready ? e : sm, std::move(message));
  }
  bool reset() {
    event_derivatives();
    xp.assign(loop.n_, 0.0);
    loop.sys_.reset(i, t, xm.data(), xp.data());
    return all_finite(xp.data(), loop.n_);
  }
  void apply() {
    const int n = loop.n_;
    if (loop.lo_.sensitivities) {
      // S+ = dR/dx E + dR/dt tau - f(t, x+) tau.
      Vec rx(static_cast<std::size_t>(n) * n), rt(n), fp(n);
      loop.sys_.reset_jacobian(i, t, xm.data(), rx.data(), rt.data());
      loop.sys_.rhs(t, xp.data(), fp.data());
      Vec sp(static_cast<std::size_t>(n) * n, 0.0);
      for (int c = 0; c < n; ++c) {
        for (int k = 0; k < n; ++k) {
          const double ekc = e[k + n * c];
          for (int r = 0; r < n; ++r) sp[r + n * c] += rx[r + n * k] * ekc;
        }
        for (int r = 0; r < n; ++r) sp[r + n * c] += (rt[r] - fp[r]) * tau[c];
      }
      loop.s_ = std::move(sp);
      loop.reset_tau_ = tau;
    }
    if (loop.opt_.record_events) loop.r_.events.push_back({t, i, xm, xp});
    loop.record(t, xm);
    loop.record(t, xp);
    loop.t_ = t;
    loop.x_ = xp;
  }
  const double* post_reset_values() const { return xp.data(); }
  void end_after(Termination why, std::string message) {
    loop.finish(why, t, xp, loop.s_, std::move(message));
  }
  void note_accumulation(const events::AccumulationDetector& a) {
    loop.r_.accumulation_time = a.time();
    loop.r_.accumulation_ratio = a.ratio();
    loop.r_.accumulation_state = a.state();
  }
  std::string counters() const { return ""; }
};

/// Applies the event of guard i at (t, x-), S- = sm (sensitivities only). Returns false when the
/// loop ends.
bool Loop::fire(int i, double t, const Vec& xm, const Vec& sm, bool at_start) {
  Apply b{*this, i, t, xm, sm, at_start, {}, {}, {}};
  return events::apply_event(book_, opt_, sys_.specs[i], t, at_start, lo_.stop_at_event, b);
}

void Loop::finish(Termination why, double t, const Vec& x, const Vec& s, std::string message) {
  r_.termination = why;
  r_.message = std::move(message);
  r_.t_final = t;
  r_.x_final = x;
  if (lo_.sensitivities) r_.sensitivity = s;
  done_ = true;
}

/// Maps a failed CVode() call to a termination at the last accepted state (t_, x_).
void Loop::fail(int flag) {
  double hcur = 0.0;
  const double hmin = opt_.h_min * std::max(1.0, std::abs(t_));
  check_flag(CVodeGetCurrentStep(mem_.get(), &hcur), "CVodeGetCurrentStep");
  const std::string name = flag_name(flag, FlagSource::Cvode);
  std::string detail = cb_.last_error.empty() ? "" : " (" + cb_.last_error + ")";
  Termination why = Termination::SolverFailure;
  std::string what = "CVODES failed with " + name;
  if (!cb_.non_finite.empty() &&
      (flag == CV_FIRST_RHSFUNC_ERR || flag == CV_REPTD_RHSFUNC_ERR ||
       flag == CV_UNREC_RHSFUNC_ERR || flag == CV_RHSFUNC_FAIL || flag == CV_CONV_FAILURE ||
       flag == CV_LSETUP_FAIL || flag == CV_ERR_FAILURE || flag == CV_SRHSFUNC_FAIL ||
       flag == CV_FIRST_SRHSFUNC_ERR || flag == CV_REPTD_SRHSFUNC_ERR ||
       flag == CV_UNREC_SRHSFUNC_ERR)) {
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
  finish(why, t_, x_, s_, what + " after " + at_time(t_) + detail);
}

LoopResult Loop::execute(double t0, const double* x0_ptr) {
  t0_ = t_ = t0;
  x_.assign(x0_ptr, x0_ptr + n_);
  if (lo_.sensitivities) {
    s_ = lo_.s0;
    if (s_.empty()) {
      s_.assign(static_cast<std::size_t>(n_) * n_, 0.0);
      for (int k = 0; k < n_; ++k) s_[k + n_ * k] = 1.0;
    }
  }
  record(t_, x_);
  set_up(t0);
  bool initialised_at_x = true;  // CVODES holds (t_, x_) as its initial state
  const double t_end = opt_.t_end;
  int just_fired = lo_.just_fired;  // the guard whose reset produced x_ (excluded from rule 2)
  Vec xn, sm, gb(std::max(m_, 1));
  while (!done_) {
    // Rule 2: a guard that fires at once at the segment start.
    if (const int i = sys_.segment_start(t_, x_.data(), just_fired); i >= 0) {
      const Vec s_start = s_;
      const Vec x_start = x_;
      if (!fire(i, t_, x_start, s_start, true)) break;
      just_fired = i;
      initialised_at_x = false;
      continue;
    }
    if (t_end - t_ <= 4.0 * kUround * std::max(1.0, std::abs(t_end))) {  // an event at t_end
      finish(Termination::ReachedTEnd, t_, x_, s_, "reached t_end = " + format_double(t_end));
      break;
    }
    if (!initialised_at_x) restart(t_);
    initialised_at_x = true;
    start_sides();

    // Integrate the segment step by step until an accepted event or the end.
    while (!done_) {
      if (attempts() >= opt_.max_steps) {
        finish(Termination::MaxSteps, t_, x_, s_,
               "max_steps = " + std::to_string(opt_.max_steps) +
                   " (accepted + rejected steps) used up at " + at_time(t_));
        break;
      }
      const double h_min = opt_.h_min * std::max(1.0, std::abs(t_));
      if (opt_.h_max > 0.0 && opt_.h_max < h_min) {
        finish(Termination::StepSizeUnderflow, t_, x_, s_,
               "h_max = " + format_double(opt_.h_max) +
                   " is below h_min max(1, |t|) = " + format_double(h_min) + " at " + at_time(t_));
        break;
      }
      check_flag(CVodeSetMinStep(mem_.get(), h_min), "CVodeSetMinStep");
      double tret = t_;
      const int flag = CVode(mem_.get(), t_end, y_.get(), &tret, CV_ONE_STEP);
      if (cb_.error) std::rethrow_exception(cb_.error);
      if (flag < 0) {
        fail(flag);
        break;
      }
      cb_.non_finite.clear();  // a step retried after a non-finite f has since succeeded
      cb_.h_underflow = false;
      const double* yp = N_VGetArrayPointer(y_.get());
      if (!all_finite(yp, n_)) {
        finish(Termination::NonFiniteState, t_, x_, s_,
               "the state became non-finite after " + at_time(t_));
        break;
      }
      const bool at_end = flag == CV_TSTOP_RETURN || tret >= t_end;
      if (m_ > 0) {
        sys_.guards(tret, yp, gb.data());
        if (!all_finite(gb.data(), m_)) {
          finish(Termination::NonFiniteState, t_, x_, s_,
                 "a guard value is not finite at " + at_time(tret));
          break;
        }
        if (std::optional<Found> ev = find_event(t_, tret, yp, gb)) {
          sample_until(ev->t, false);
          if (lo_.sensitivities) sensitivity_at(ev->t, sm);
          if (!fire(ev->guard, ev->t, ev->x, sm, false)) break;
          just_fired = ev->guard;
          initialised_at_x = false;
          break;  // re-initialise at the event
        }
      }
      t_ = tret;
      x_.assign(yp, yp + n_);
      if (lo_.sensitivities) sensitivity_at(tret, s_);
      g_.assign(gb.begin(), gb.end());
      sides_.end_of_step(m_);  // the guards still on their surface keep their side
      sample_until(t_, true);
      if (opt_.output_dt == 0.0 || (at_end && (r_.t.empty() || r_.t.back() != t_))) record(t_, x_);
      if (at_end)
        finish(Termination::ReachedTEnd, t_, x_, s_, "reached t_end = " + format_double(t_end));
    }
  }
  collect_counters();
  r_.steps = steps_;
  r_.rejected_steps = rejected_;
  r_.rhs_evaluations = rhs_evals_;
  r_.sens_rhs_evaluations = sens_evals_;
  return std::move(r_);
}

}  // namespace

LoopResult event_loop(const ErasedSystem& sys, double t0, const double* x0,
                      const IntegratorOptions& opt, const LoopOptions& lo) {
  opt.validate();
  require_finite("t0", t0);
  require(opt.t_end > t0, "t_end", opt.t_end, "t_end > t0 = " + format_double(t0));
  const double h_min = opt.h_min * std::max(1.0, std::abs(t0));
  require(opt.h_max == 0.0 || opt.h_max >= h_min, "h_max", opt.h_max,
          "0 (unbounded) or h_max >= h_min max(1, |t0|) = " + format_double(h_min) + " [s]");
  for (int k = 0; k < sys.dim; ++k) require_finite("x0[" + std::to_string(k) + "]", x0[k]);
  SWC_CHECK(sys.dim > 0 && sys.rhs && sys.guards && sys.admissible && sys.reset &&
                sys.segment_start && sys.guard_rates,
            "incomplete ErasedSystem");
  require(lo.just_fired >= -1 && lo.just_fired < sys.num_guards(), "just_fired", lo.just_fired,
          "-1 or a guard index of the system");
  require(!(lo.sensitivities && lo.iteration == CvodesIteration::FixedPoint), "iteration", 1.0,
          "Newton (0) with sensitivities: fixed-point iteration is for plain hybrid runs");
  if (lo.sensitivities) {
    SWC_CHECK(sys.jacobian && sys.guard_gradient && sys.reset_jacobian,
              "an ErasedSystem without derivatives cannot give sensitivities");
    const std::size_t nn = static_cast<std::size_t>(sys.dim) * sys.dim;
    require(lo.s0.empty() || lo.s0.size() == nn, "s0", static_cast<double>(lo.s0.size()),
            "empty (the identity) or n * n = " + std::to_string(nn) + " entries");
    require(sundials::all_finite(lo.s0.data(), static_cast<int>(lo.s0.size())), "s0", 0.0,
            "finite entries");
  }
  Loop loop(sys, opt, lo);
  return loop.execute(t0, x0);
}

RunResult run(const ErasedSystem& sys, double t0, const double* x0, const IntegratorOptions& opt) {
  return run(sys, t0, x0, opt, CvodesSolver{});
}

RunResult run(const ErasedSystem& sys, double t0, const double* x0, const IntegratorOptions& opt,
              const CvodesSolver& solver) {
  LoopOptions lo;
  lo.method = solver.method;
  lo.iteration = solver.iteration;
  LoopResult r = event_loop(sys, t0, x0, opt, lo);
  return std::move(static_cast<RunResult&>(r));
}

SensitivityRun run_sensitivity(const ErasedSystem& sys, double t0, const double* x0,
                               const IntegratorOptions& opt, CvodesMethod method) {
  LoopOptions lo;
  lo.method = method;
  lo.sensitivities = true;
  LoopResult r = event_loop(sys, t0, x0, opt, lo);
  SensitivityRun s;
  static_cast<RunResult&>(s) = std::move(static_cast<RunResult&>(r));
  s.sensitivity = std::move(r.sensitivity);
  s.sensitivity_ok = r.sensitivity_ok;
  s.sensitivity_message = std::move(r.sensitivity_message);
  return s;
}

}  // namespace swc::cvodes_detail

namespace swc {

const char* to_string(CvodesMethod m) {
  return m == CvodesMethod::Bdf ? "bdf" : "adams";
}

const char* to_string(CvodesIteration i) {
  return i == CvodesIteration::Newton ? "newton" : "fixed_point";
}

}  // namespace swc
