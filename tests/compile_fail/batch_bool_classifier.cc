// Must not compile: integrate_batch with a classifier that returns bool. The results would be
// stored in a std::vector<bool>, which packs eight runs into a byte, and the worker threads write
// neighbouring runs at the same time (a data race). integrate_batch rejects it with a
// static_assert; the CTest test compile_fail.batch_bool_classifier builds this file and passes only
// when the compiler prints that message. With -DSWC_CLASSIFIER_TYPE=char the same file compiles
// (compile_fail.batch_char_classifier_control), so the failure is the static_assert, nothing else.
#include <array>
#include <span>
#include <vector>

#include "common/canonical_systems.h"
#include "swc/integrate/batch.h"

#ifndef SWC_CLASSIFIER_TYPE
#define SWC_CLASSIFIER_TYPE bool
#endif

int main() {
  const swc::testing::BouncingBall ball;
  const std::vector<std::array<double, 2>> x0 = {{1.0, 0.0}, {2.0, 0.0}};
  swc::BatchOptions bo;
  bo.integrator.t_end = 0.1;
  const auto r = swc::integrate_batch(
      ball, 0.0, std::span<const std::array<double, 2>>(x0), bo,
      [](std::size_t, const swc::HybridRunResult<2>& run) -> SWC_CLASSIFIER_TYPE {
        return static_cast<SWC_CLASSIFIER_TYPE>(run.events.empty());
      });
  return static_cast<int>(r.classes.size()) == 2 ? 0 : 1;
}
