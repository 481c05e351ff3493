// The memory estimate made before sampling (pipeline/resource_estimate.h): its counts match
// what the sampler then produces, and a job over the limit is refused with the estimate.
#include "pipeline/resource_estimate.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"
#include "tests/test_paths.h"
#include "util/error.h"

namespace pba {
namespace {

TEST(ResourceEstimate, CountsFollowVolumeAndAreaOverSpacing) {
  const ResourceEstimate e =
      estimate_resources({{"cube", 1.0, 6.0, 0.1, 0.05}}, 1280, 720, /*render=*/true);
  EXPECT_NEAR(e.phyxels, 1000, 1e-9);
  EXPECT_NEAR(e.surfels, 0.7 * 6.0 / 0.0025, 1e-9);
  EXPECT_EQ(e.pixels, 1280.0 * 720.0);
  EXPECT_GT(e.phyxel_bytes, 913 * 1000.0);  // at least the simulator's measured state
  EXPECT_EQ(estimate_resources({{"cube", 1.0, 6.0, 0.1, 0.05}}, 1280, 720, false).frame_bytes, 0);
}

// The estimate is made from the spec; the samplers must then produce about as many points.
TEST(ResourceEstimate, MatchesTheSampledScene) {
  const double pi = 3.14159265358979;
  const struct {
    const char* shape;
    double area;
  } cases[] = {{"shape = \"sphere\"\nsize = 0.1\n", 4 * pi * 0.01},
               {"shape = \"box\"\nsize = [0.3, 0.1, 0.2]\n", 2 * (0.03 + 0.02 + 0.06)},
               {"shape = \"torus\"\nsize = [0.15, 0.05]\n", 4 * pi * pi * 0.15 * 0.05}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.shape);
    const JobSpec job =
        parse_job(std::string("[[object]]\n") + c.shape + "phyxel_spacing = 0.02\n", "job.toml");
    const Scene scene = build_scene(job);
    const ObjectSummary& s = scene.objects.at(0);
    const double spacing = job.objects[0].phyxel_spacing;
    const ResourceEstimate e =
        estimate_resources({{"o", s.volume, c.area, spacing, spacing / 3}}, 16, 16, false);
    EXPECT_NEAR(e.phyxels / static_cast<double>(s.phyxels), 1.0, 0.25);
    EXPECT_NEAR(e.surfels / static_cast<double>(s.surfels), 1.0, 0.35);
  }
}

// Per phyxel, the estimate is at least the state the simulator then holds, damped or not (the
// benchmark jobs: a 10k box, and the same in the render jobs' damping and hourglass).
TEST(ResourceEstimate, CoversTheSimulatorsState) {
  for (const char* name : {"box_10k.toml", "box_10k_damped.toml"}) {
    SCOPED_TRACE(name);
    const JobSpec job = load_job(test_paths::source_dir() + std::string("/bench/jobs/") + name);
    const Simulator sim(build_scene(job, false, false).sim);
    const double n = static_cast<double>(sim.phyxels().size());
    const ResourceEstimate e = estimate_resources(object_extents(job), 16, 16, false);
    EXPECT_GE(e.phyxel_bytes / e.phyxels, static_cast<double>(sim.state_bytes()) / n);
    EXPECT_LE(e.phyxel_bytes / e.phyxels, 1.2 * static_cast<double>(sim.state_bytes()) / n);
  }
}

TEST(ResourceEstimate, OverTheLimitIsAnInputErrorWithTheEstimate) {
  const ResourceEstimate e = estimate_resources({{"cube", 1.0, 6.0, 0.001, 0.01}}, 64, 64, true);
  try {
    check_memory(e, MemoryLimit{1e9, "MemAvailable"}, "job.toml");
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string m = error.what();
    EXPECT_NE(
        m.find("job.toml: the job needs an estimated 1.02e+03 GiB of memory (about 1e+09 phyxels"),
        std::string::npos)
        << m;
    EXPECT_NE(m.find("more than the 954 MiB available (MemAvailable)"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(check_memory(e, MemoryLimit{1e13, "MemAvailable"}, "job.toml"));
  EXPECT_NO_THROW(check_memory(e, std::nullopt, "job.toml"));
}

TEST(ResourceEstimate, AvailableMemoryIsReadAndBelowTheMachineTotal) {
  const std::optional<MemoryLimit> m = available_memory();
  ASSERT_TRUE(m.has_value()) << "/proc/meminfo is readable on Linux";
  EXPECT_GT(m->bytes, 0);
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double total_kb = 0;
  meminfo >> key >> total_kb;
  ASSERT_EQ(key, "MemTotal:");
  EXPECT_LE(m->bytes, total_kb * 1024);
}

}  // namespace
}  // namespace pba
