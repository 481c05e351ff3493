// The accuracy studies' job files (bench/jobs/, docs/accuracy.md) through the scene builder and
// the simulator, as `pba simulate` runs them: the clamped cantilever at 4 phyxels through the
// thickness settles within 3 % of Timoshenko's deflection (the old sampler, lattice nodes on the
// faces with jitter and equal volumes, made this beam 65 % too soft at 6 through the thickness),
// and every bench job is a beam the harness can read.
#include <gtest/gtest.h>

#include <string>

#include "job_beam.h"
#include "tests/test_paths.h"

namespace pba {
namespace {

std::string bench_job(const std::string& name) {
  return std::string(PBA_SOURCE_DIR) + "/bench/jobs/" + name + ".toml";
}

TEST(JobBeam, CantileverJobSettlesNearTimoshenko) {
  const JobSpec job = beam::with_thickness_phyxels(load_job(bench_job("cantilever")), 4);
  const beam::BeamRun r = beam::static_tip(job);
  ASSERT_TRUE(r.ok) << "did not settle";
  EXPECT_EQ(r.phyxels, 34u * 4u * 4u);  // 2 layers in the wall, 32 in front of it
  // Measured: -0.81 % (Euler-Bernoulli: +0.80 %).
  EXPECT_LT(std::abs(r.error()), 0.03)
      << "deflection " << r.simulated << " m, Timoshenko " << r.reference << " m";
}

// With the render jobs' hourglass control (0.1): a bending field is not affine, so the term
// stiffens the beam a little (its bond errors grow with the curvature times |X|^2).
TEST(JobBeam, CantileverWithHourglassControlStaysNearTimoshenko) {
  JobSpec job = beam::with_thickness_phyxels(load_job(bench_job("cantilever")), 4);
  job.objects[0].material.hourglass = 0.1;
  const beam::BeamRun r = beam::static_tip(job);
  ASSERT_TRUE(r.ok) << "did not settle";
  // Measured: -3.22 % (without hourglass control -0.81 %; the per-bond weights 1/|X|^2 before
  // the fourth round of issue 14 gave -2.72 %).
  EXPECT_LT(std::abs(r.error()), 0.04)
      << "deflection " << r.simulated << " m, Timoshenko " << r.reference << " m";
}

TEST(JobBeam, BenchJobsAreClampedBeams) {
  for (const char* name : {"cantilever", "cantilever_pinned", "cantilever_rotated", "plate"}) {
    const JobSpec job = load_job(bench_job(name));
    const beam::JobBeam b = beam::job_beam(job);
    EXPECT_GT(b.length, 5 * b.side) << name;
    // Every spacing the bench uses tiles the box: the wall face is a cell boundary.
    for (int n_h : {4, 6, 8, 10}) {
      const double cells = job.objects[0].size[0] / (b.side / n_h);
      EXPECT_NEAR(cells, std::round(cells), 1e-9) << name << " n_h " << n_h;
    }
  }
}

}  // namespace
}  // namespace pba
