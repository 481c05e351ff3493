// The scene builder's phyxels carry each object's mass distribution (geometry/volume_sampler.h):
// at 6 phyxels across the smallest dimension, unrotated and rotated, the phyxels' centre of
// mass and inertia tensor are the placed solid's within 1 %, and their masses sum to density x
// volume.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <string>

#include "../geometry/geometry_test_util.h"
#include "../geometry/solid_moments.h"
#include "geometry/mesh_loader.h"
#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

namespace pba {
namespace {

struct Shape {
  std::string keys;  // shape, size, mesh: the object's lines
  test::Moments exact;
  double smallest;  // smallest extent of the bounds
};

std::vector<Shape> shapes() {
  const TriangleMesh bunny = load_mesh(test::bunny_path());
  Eigen::Vector3d lo = bunny.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : bunny.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  return {
      {"shape = \"box\"\nsize = [0.3, 0.12, 0.2]", test::box_moments({0.3, 0.12, 0.2}), 0.12},
      {"shape = \"sphere\"\nsize = [0.1]", test::sphere_moments(0.1), 0.2},
      {"shape = \"cylinder\"\nsize = [0.05, 0.2]", test::cylinder_moments(0.05, 0.2), 0.1},
      {"shape = \"torus\"\nsize = [0.1, 0.03]", test::torus_moments(0.1, 0.03), 0.06},
      {"shape = \"capsule\"\nsize = [0.04, 0.1]", test::capsule_moments(0.04, 0.1), 0.08},
      {"shape = \"mesh\"\nmesh = \"" + test::bunny_path() + "\"\nscale = 0.35",
       test::mesh_moments(bunny, 0.35), 0.35 * (hi - lo).minCoeff()},
  };
}

// Rotation about x, then y, then z (degrees), as the job's `rotation`.
Eigen::Matrix3d rotation(const Eigen::Vector3d& deg) {
  const double k = std::numbers::pi / 180;
  return (Eigen::AngleAxisd(deg.z() * k, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(deg.y() * k, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(deg.x() * k, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(SceneSampling, PhyxelsCarryTheMassDistributionRotatedAndNot) {
  const Eigen::Vector3d position(0.3, 0.8, -0.2);
  for (const Shape& s : shapes()) {
    for (const Eigen::Vector3d& deg : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(30, 50, 20)}) {
      const std::string job =
          "[[object]]\n" + s.keys + "\nposition = [0.3, 0.8, -0.2]\nrotation = [" +
          std::to_string(deg.x()) + ", " + std::to_string(deg.y()) + ", " +
          std::to_string(deg.z()) + "]\nphyxel_spacing = " + std::to_string(s.smallest / 6) +
          "\n[object.material]\ndensity = 800\n";
      const Scene scene = build_scene(parse_job(job, "job.toml"), false);
      const Simulator sim(scene.sim);
      const Phyxels& p = sim.phyxels();
      double mass = 0;
      for (double m : p.mass) mass += m;
      EXPECT_NEAR(mass, 800 * s.exact.volume, 1e-6 * mass) << s.keys;  // mesh volume: 1e-6
      EXPECT_NEAR(mass, scene.objects[0].mass, 1e-12 * mass) << s.keys;
      test::Moments placed = s.exact;
      const Eigen::Matrix3d r = rotation(deg);
      placed.centre = position + r * s.exact.centre;
      placed.second = r * s.exact.second * r.transpose();
      const test::Moments m = test::point_moments(p.rest, p.volume);
      EXPECT_LT(test::centre_error(m, placed), 0.01) << s.keys << " rotated " << deg.transpose();
      EXPECT_LT(test::inertia_error(m, placed), 0.01) << s.keys << " rotated " << deg.transpose();
    }
  }
}

// `simulate` without the cache or the surfel export samples no surfels (set-up time): the
// simulator's input is the same either way, and nothing is left half-sampled.
TEST(SceneSampling, WithoutSurfelsTheSimulationSetupIsTheSame) {
  const JobSpec job = parse_job(
      "[[object]]\nshape = \"torus\"\nsize = [0.1, 0.03]\nposition = [0, 0.5, 0]\n"
      "phyxel_spacing = 0.01\n[[collider]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\n"
      "radius = 0.1\n",
      "job.toml");
  const Scene with = build_scene(job, false, true), without = build_scene(job, false, false);
  EXPECT_GT(with.surfels.size(), 100u);
  EXPECT_GT(with.static_surfels.size(), 100u);
  EXPECT_EQ(without.surfels.size(), 0u);
  EXPECT_EQ(without.static_surfels.size(), 0u);
  EXPECT_EQ(without.objects.at(0).surfels, 0u);
  ASSERT_EQ(with.sim.bodies.size(), without.sim.bodies.size());
  const BodySetup &a = with.sim.bodies[0], &b = without.sim.bodies[0];
  EXPECT_GT(a.rest.size(), 100u);
  EXPECT_EQ(a.rest, b.rest);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.volume, b.volume);
  EXPECT_EQ(with.sim.colliders.size(), without.sim.colliders.size());
}

}  // namespace
}  // namespace pba
