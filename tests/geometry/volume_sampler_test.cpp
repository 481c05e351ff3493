#include "geometry/volume_sampler.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "geometry/mesh_loader.h"
#include "geometry_test_util.h"

namespace pba {
namespace {

TEST(GeomVolumeSampler, BoxGivesExactLatticeCount) {
  const auto box = make_box({1.05, 0.55, 0.35});
  // 11 x 6 x 4 lattice points fit, the next layer is beyond reach of the jitter.
  for (double jitter : {0.0, 0.2}) {
    const auto points = sample_volume(*box, 0.1, jitter, 1);
    EXPECT_EQ(points.size(), 11u * 6u * 4u) << "jitter " << jitter;
    for (const Eigen::Vector3d& p : points) {
      ASSERT_TRUE(box->contains(p));
      // Within jitter of the lattice, which is symmetric about the centre.
      const Eigen::Vector3d lattice_offset(0.0, 0.05, 0.05);
      for (int a = 0; a < 3; ++a) {
        const double t = (p[a] - lattice_offset[a]) / 0.1;
        ASSERT_LE(std::abs(t - std::round(t)), jitter + 1e-9) << p.transpose();
      }
    }
  }
}

TEST(GeomVolumeSampler, DeterministicSeededAndThreadIndependent) {
  const auto sphere = make_sphere(0.5);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = sample_volume(*sphere, 0.05, 0.3, 9);
  omp_set_num_threads(2);
  const auto two = sample_volume(*sphere, 0.05, 0.3, 9);
  const auto again = sample_volume(*sphere, 0.05, 0.3, 9);
  const auto other = sample_volume(*sphere, 0.05, 0.3, 10);
  omp_set_num_threads(threads);
  EXPECT_EQ(one, two);
  EXPECT_EQ(two, again);
  EXPECT_NE(two, other);
  for (const Eigen::Vector3d& p : two) ASSERT_LE(p.norm(), 0.5);
}

TEST(GeomVolumeSampler, SphereCountMatchesVolume) {
  // Jittered samples near the surface are kept with the right probability.
  const auto sphere = make_sphere(0.5);
  const double spacing = 0.025;
  const auto points = sample_volume(*sphere, spacing, 0.4, 3);
  EXPECT_NEAR(points.size() * std::pow(spacing, 3), sphere->volume(), 0.005 * sphere->volume());
}

TEST(GeomVolumeSampler, BunnyVolumeMatchesLatticeCount) {
  const auto bunny = make_mesh_solid(load_mesh(test::bunny_path()), 1.0, "bunny.obj");
  // Observed: -0.05 % (0.0125, jitter 0.25), +0.05 % (0.01, no jitter).
  const double spacing = 0.0125;
  const auto points = sample_volume(*bunny, spacing, 0.25, 1);
  EXPECT_NEAR(points.size() * std::pow(spacing, 3), bunny->volume(), 0.002 * bunny->volume());
}

TEST(GeomVolumeSampler, RejectsBadArguments) {
  const auto box = make_box({1.0, 1.0, 1.0});
  test::expect_input_error([&] { sample_volume(*box, 0.0, 0.0, 0); }, {"spacing"});
  test::expect_input_error([&] { sample_volume(*box, 0.1, 0.5, 0); }, {"jitter"});
}

}  // namespace
}  // namespace pba
