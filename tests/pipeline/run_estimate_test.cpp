// validate's estimate: phyxel-steps over the calibrated throughput, and the warning above an
// hour (through the binary, on a job that validates in a moment but would run for days).
#include "pipeline/run_estimate.h"

#include <gtest/gtest.h>

#include "e2e_util.h"

namespace pba {
namespace {

TEST(RunEstimate, PhyxelStepsOverThroughput) {
  const RunEstimate e = estimate_run(10000, 900, 2, 10 << 20);
  EXPECT_DOUBLE_EQ(e.phyxel_steps, 9e6);
  EXPECT_DOUBLE_EQ(e.seconds, 9e6 / (2 * kPhyxelStepsPerSecondPerThread));
  EXPECT_EQ(e.str(),
            "9e+06 phyxel-steps, about 8 s of simulation on 2 threads, simulator "
            "state 10 MiB");
  EXPECT_EQ(format_duration(95), "1 min 35 s");
  EXPECT_EQ(format_duration(3 * 3600), "3.0 hours");
  EXPECT_EQ(format_duration(5 * 86400), "5.0 days");
}

TEST(RunEstimate, ValidateWarnsAboveAnHour) {
  e2e::TempDir tmp;
  const std::string job = tmp.file("long.toml");
  e2e::write_text(job, "[simulation]\nduration = 200000.0\n[[object]]\n");
  e2e::ProcessResult r = e2e::run_pba({"validate", job}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << e2e::describe(r);
  EXPECT_NE(r.out.find("estimate: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("warning: the simulation alone is estimated at"), std::string::npos)
      << r.out;
  e2e::write_text(job, "[simulation]\nduration = 0.1\n[[object]]\n");
  r = e2e::run_pba({"validate", job}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << e2e::describe(r);
  EXPECT_NE(r.out.find("estimate: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pba
