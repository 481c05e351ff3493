// The short subset of the stability stress suite (`pba stress --quick`): nothing explodes,
// a step beyond the limit is stopped by the watchdog with its message, the step a job gets is
// stable, and the bisected largest stable step lies between the default step and twice the
// measured limit. The quick set holds the render jobs' material (hourglass 0.1, damping 0.002 s)
// and the report says which hourglass and damping the cases ran with.
#include "tools/stress_cases.h"
#include "tools/stress_report.h"

#include <gtest/gtest.h>

#include <string>

namespace pba {
namespace {

TEST(Stress, QuickSuiteHasNoExplosionsAndTheWatchdogStopsOversizedSteps) {
  int stopped_oversized = 0, stable_default = 0, stable_hourglass = 0;
  std::vector<StressResult> results;
  for (const StressCase& c : stress_cases(/*quick=*/true)) {
    const StressResult r = run_stress_case(c);
    results.push_back(r);
    EXPECT_NE(r.outcome, StressOutcome::Exploded) << r.name << ": " << r.message;
    if (r.group == "drop" && r.hourglass > 0) {  // a scene as the render jobs write it
      EXPECT_EQ(r.hourglass, 0.1) << r.name;
      EXPECT_EQ(r.damping, 0.002) << r.name;
      EXPECT_EQ(r.outcome, StressOutcome::Stable) << r.name << ": " << r.message;
      stable_hourglass += r.outcome == StressOutcome::Stable;
    }
    if (r.group != "grid") continue;
    if (r.step_factor > 1) {
      // Twice the limit must blow up, and the watchdog must say so (not run on silently).
      EXPECT_EQ(r.outcome, StressOutcome::Stopped) << r.name;
      EXPECT_NE(r.message.find("unstable"), std::string::npos) << r.message;
      stopped_oversized += r.outcome == StressOutcome::Stopped;
    } else if (r.young >= 1e5) {  // stiff enough to carry its own weight
      EXPECT_EQ(r.outcome, StressOutcome::Stable) << r.name << ": " << r.message;
      stable_default += r.outcome == StressOutcome::Stable;
    }
  }
  EXPECT_GE(stopped_oversized, 4);
  EXPECT_GE(stable_default, 2);
  EXPECT_GE(stable_hourglass, 2);
  const std::string md = stress_markdown(results, {});
  EXPECT_NE(md.find("0 exploded (damping 0 to 0.003 s, hourglass 0 to 0.1)"), std::string::npos)
      << md;
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), static_cast<long>(results.size()) + 4);
}

TEST(Stress, LargestStableStepLiesBetweenTheDefaultStepAndTwiceTheLimit) {
  const std::vector<StressCase> cases = step_search_cases(/*quick=*/true);
  ASSERT_FALSE(cases.empty());
  const StepSearch s = largest_stable_step(cases[0], 3);
  EXPECT_GE(s.largest_stable, s.default_step);
  EXPECT_LT(s.largest_stable, 2 * s.stable_limit);
  EXPECT_GT(s.cfl_formula, 0);
}

}  // namespace
}  // namespace pba
