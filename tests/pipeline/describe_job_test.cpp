// validate of a huge job (issue 15: a 4M-phyxel job ran for 8 minutes): it is sampled at a
// coarser spacing and the counts and time step are scaled, so it answers in bounded time; a
// small job is described as sampled.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "job/job_parser.h"
#include "pipeline/run_job.h"

namespace pba {
namespace {

std::string sphere(double spacing) {
  return "[[object]]\nshape = \"sphere\"\nsize = [0.5]\nphyxel_spacing = " +
         std::to_string(spacing) + "\n[camera]\nposition = [0.0, 0.3, 3.0]\n";
}

double number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(text, m, std::regex(pattern + "([0-9.e+-]+)"))) << text;
  return m.empty() ? NAN : std::stod(m[1]);
}

TEST(DescribeJob, AHugeJobIsEstimatedFromACoarserSample) {
  // 4.2 M phyxels at 5 mm; the 50 k-phyxel sample is at 4.4 times the spacing.
  const std::string text = describe_job(parse_job(sphere(0.005), "huge.toml"));
  EXPECT_NE(text.find("not sampled in full"), std::string::npos) << text;
  const double phyxels = number_after(text, "object 'object0': about ");
  EXPECT_NEAR(phyxels, 4.19e6, 0.15 * 4.19e6) << text;  // volume / spacing^3
  // The step scales with the spacing: the same job at 2.5 cm, sampled in full, has a step 5x
  // larger.
  const std::string small = describe_job(parse_job(sphere(0.025), "small.toml"));
  EXPECT_EQ(small.find("not sampled in full"), std::string::npos) << small;
  const double dt = number_after(text, "time step "), dt_small = number_after(small, "time step ");
  EXPECT_NEAR(dt_small / dt, 5.0, 0.75) << text << small;
}

}  // namespace
}  // namespace pba
