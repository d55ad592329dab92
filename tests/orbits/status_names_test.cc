// Status enums print the names that CSV cells and reports carry: every enumerator has its
// documented spelling (listed here, not taken from the code), and no two enumerators share one.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swc/orbits/continuation.h"
#include "swc/orbits/fixed_point_status.h"
#include "swc/orbits/floquet.h"
#include "swc/orbits/monodromy.h"
#include "swc/orbits/periodic_schur.h"
#include "swc/orbits/section_map.h"
#include "swc/orbits/section_sensitivity.h"

namespace swc::orbits {
namespace {

/// Checks to_string(e) == name for each pair, that the list covers the enumerators 0..n-1 in
/// declaration order (enums without explicit values), and that the names are distinct.
template <class E>
void expect_names(const std::vector<std::pair<E, std::string>>& names) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& [e, name] = names[i];
    EXPECT_EQ(static_cast<std::size_t>(e), i) << name << ": the list must follow the enum";
    EXPECT_EQ(std::string(to_string(e)), name);
    EXPECT_TRUE(seen.insert(to_string(e)).second) << "duplicate name " << to_string(e);
  }
  // One past the last listed value is not an enumerator: its name is the fallback.
  EXPECT_EQ(std::string(to_string(static_cast<E>(names.size()))), "unknown")
      << "an enumerator is missing from the list";
}

TEST(StatusNames, Stability) {
  expect_names<Stability>({{Stability::Stable, "stable"},
                           {Stability::Unstable, "unstable"},
                           {Stability::Neutral, "neutral"},
                           {Stability::NotAvailable, "n/a"}});
}

TEST(StatusNames, PointType) {
  expect_names<PointType>({{PointType::Start, "start"},
                           {PointType::Regular, "regular"},
                           {PointType::End, "end"},
                           {PointType::Fold, "fold"},
                           {PointType::BranchPoint, "branch_point"},
                           {PointType::PeriodDoubling, "period_doubling"},
                           {PointType::NeimarkSacker, "neimark_sacker"}});
}

TEST(StatusNames, Symmetry) {
  expect_names<Symmetry>({{Symmetry::Symmetric, "symmetric"},
                          {Symmetry::Antisymmetric, "antisymmetric"},
                          {Symmetry::Mixed, "mixed"},
                          {Symmetry::NotAvailable, "n/a"}});
}

TEST(StatusNames, CorrectorStatus) {
  expect_names<CorrectorStatus>({{CorrectorStatus::Converged, "converged"},
                                 {CorrectorStatus::NoConvergence, "no_convergence"},
                                 {CorrectorStatus::Diverged, "diverged"},
                                 {CorrectorStatus::SingularJacobian, "singular_jacobian"},
                                 {CorrectorStatus::EvalFailure, "eval_failure"},
                                 {CorrectorStatus::TangentTurned, "tangent_turned"},
                                 {CorrectorStatus::NoTangent, "no_tangent"},
                                 {CorrectorStatus::NotAPeriodDoubling, "not_a_period_doubling"},
                                 {CorrectorStatus::StartFailure, "start_failure"}});
  // The status cells: the evaluation's failure after "eval_failure: ", a caller's start failure
  // alone, every other status by its name (a detail is ignored there).
  EXPECT_EQ(status_text(CorrectorStatus::EvalFailure, "stride_fell"), "eval_failure: stride_fell");
  EXPECT_EQ(status_text(CorrectorStatus::StartFailure, "guess_flow_no_event"),
            "guess_flow_no_event");
  EXPECT_EQ(status_text(CorrectorStatus::StartFailure, ""), "start_failure");
  EXPECT_EQ(status_text(CorrectorStatus::Diverged, "x"), "diverged");
  BranchPoint b;
  EXPECT_TRUE(b.converged());
  EXPECT_EQ(b.status_text(), "converged");
  b.status = CorrectorStatus::EvalFailure;
  b.failure = "non_finite_residual";
  EXPECT_FALSE(b.converged());
  EXPECT_EQ(b.status_text(), "eval_failure: non_finite_residual");
}

TEST(StatusNames, BranchStatus) {
  expect_names<BranchStatus>({{BranchStatus::ReachedBound, "reached_bound"},
                              {BranchStatus::MaxPoints, "max_points"},
                              {BranchStatus::CorrectorFailure, "corrector_failure"},
                              {BranchStatus::StartFailure, "start_failure"},
                              {BranchStatus::SwitchFailure, "switch_failure"}});
}

TEST(StatusNames, FloquetStatus) {
  expect_names<FloquetStatus>(
      {{FloquetStatus::Ok, "ok"},
       {FloquetStatus::NotComputed, "not_computed"},
       {FloquetStatus::SectionFailure, "section_failure"},
       {FloquetStatus::NotClosed, "not_closed"},
       {FloquetStatus::MonodromyFailure, "monodromy_failure"},
       {FloquetStatus::CvodesFailure, "cvodes_failure"},
       {FloquetStatus::SectionFailureInDerivative, "section_failure_in_derivative"},
       {FloquetStatus::NonFinite, "non_finite"},
       {FloquetStatus::EventMismatch, "event_mismatch"}});
  EXPECT_EQ(status_text(FloquetStatus::SectionFailure, "terminal"), "section_terminal");
  EXPECT_EQ(status_text(FloquetStatus::SectionFailure, "no_event"), "section_no_event");
  EXPECT_EQ(status_text(FloquetStatus::MonodromyFailure, "grazing"), "monodromy_grazing");
  EXPECT_EQ(status_text(FloquetStatus::CvodesFailure, "step_failure"), "cvodes_step_failure");
  EXPECT_EQ(status_text(FloquetStatus::NotClosed, "ignored"), "not_closed");
  EXPECT_EQ(status_text(FloquetStatus::SectionFailure, ""), "section_failure");
  const FloquetResult r;
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status_text(), "not_computed");
}

TEST(StatusNames, MonodromyStatus) {
  expect_names<MonodromyStatus>({{MonodromyStatus::Ok, "ok"},
                                 {MonodromyStatus::NotOnGuard, "not_on_guard"},
                                 {MonodromyStatus::Grazing, "grazing"},
                                 {MonodromyStatus::SectionFailure, "section_failure"},
                                 {MonodromyStatus::LaneMismatch, "lane_mismatch"}});
  MonodromyResult<2> m;
  m.status = MonodromyStatus::SectionFailure;
  m.section_status = SectionStatus::OtherGuard;
  EXPECT_EQ(m.status_text(), "other_guard");
  m.status = MonodromyStatus::Grazing;
  EXPECT_EQ(m.status_text(), "grazing");
}

TEST(StatusNames, FloquetClass) {
  expect_names<FloquetClass>({{FloquetClass::Elliptic, "elliptic"},
                              {FloquetClass::Hyperbolic, "hyperbolic"},
                              {FloquetClass::Parabolic, "parabolic"},
                              {FloquetClass::Stable, "stable"},
                              {FloquetClass::Unstable, "unstable"},
                              {FloquetClass::Undetermined, "undetermined"}});
}

TEST(StatusNames, FixedPointStatus) {
  expect_names<FixedPointStatus>(
      {{FixedPointStatus::Converged, "converged"},
       {FixedPointStatus::NoConvergence, "no_convergence"},
       {FixedPointStatus::ResidualAboveTol, "residual_above_tol"},
       {FixedPointStatus::MapFailureAtStart, "map_failure_at_start"},
       {FixedPointStatus::MapFailureAtSolution, "map_failure_at_solution"},
       {FixedPointStatus::SolverFailure, "solver_failure"}});
}

TEST(StatusNames, PeriodicQrStatus) {
  expect_names<PeriodicQrStatus>(
      {{PeriodicQrStatus::Converged, "converged"}, {PeriodicQrStatus::MaxSweeps, "max_sweeps"}});
}

TEST(StatusNames, SectionStatus) {
  // The return map's statuses: the failure cells of every orbit tool on any system (the compass's
  // stride maps included: a fall is "terminal", a missing touchdown "no_event").
  expect_names<SectionStatus>({{SectionStatus::Ok, "ok"},
                               {SectionStatus::Terminal, "terminal"},
                               {SectionStatus::OtherGuard, "other_guard"},
                               {SectionStatus::EventAtStart, "event_at_start"},
                               {SectionStatus::NoEvent, "no_event"},
                               {SectionStatus::StepFailure, "step_failure"},
                               {SectionStatus::EventTimeFailure, "event_time_failure"}});
}

TEST(StatusNames, SensitivityStatus) {
  expect_names<SensitivityStatus>({{SensitivityStatus::Ok, "ok"},
                                   {SensitivityStatus::Terminal, "terminal"},
                                   {SensitivityStatus::OtherGuard, "other_guard"},
                                   {SensitivityStatus::EventAtStart, "event_at_start"},
                                   {SensitivityStatus::NoEvent, "no_event"},
                                   {SensitivityStatus::MaxSteps, "max_steps"},
                                   {SensitivityStatus::StepSizeUnderflow, "step_size_underflow"},
                                   {SensitivityStatus::NonFinite, "non_finite"},
                                   {SensitivityStatus::Grazing, "grazing"},
                                   {SensitivityStatus::SolverFailure, "solver_failure"}});
}

}  // namespace
}  // namespace swc::orbits
