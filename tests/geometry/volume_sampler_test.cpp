#include "geometry/volume_sampler.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <functional>
#include <numeric>

#include "geometry/mesh_loader.h"
#include "geometry_test_util.h"
#include "solid_moments.h"

namespace pba {
namespace {

double total(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

struct Case {
  const char* name;
  std::function<std::unique_ptr<Solid>()> solid;
  test::Moments exact;
};

std::vector<Case> cases() {
  const TriangleMesh bunny = load_mesh(test::bunny_path());
  return {
      {"box",
       [] {
         return make_box({0.3, 0.12, 0.2});
       },
       test::box_moments({0.3, 0.12, 0.2})},
      {"sphere", [] { return make_sphere(0.1); }, test::sphere_moments(0.1)},
      {"cylinder", [] { return make_cylinder(0.05, 0.2); }, test::cylinder_moments(0.05, 0.2)},
      {"torus", [] { return make_torus(0.1, 0.03); }, test::torus_moments(0.1, 0.03)},
      {"capsule", [] { return make_capsule(0.04, 0.1); }, test::capsule_moments(0.04, 0.1)},
      {"bunny", [bunny] { return make_mesh_solid(bunny, 0.35, "bunny.obj"); },
       test::mesh_moments(bunny, 0.35)},
  };
}

double smallest_extent(const Solid& s) {
  const Aabb b = s.bounds();
  return (b.max - b.min).minCoeff();
}

// Six phyxels across the smallest dimension: the phyxels' centre of mass and inertia tensor are
// the solid's within 1 %, their volumes sum to the solid's.
TEST(GeomVolumeSampler, PhyxelsCarryTheSolidsMassDistribution) {
  for (const Case& c : cases()) {
    const auto solid = c.solid();
    EXPECT_NEAR(solid->volume(), c.exact.volume, 1e-6 * c.exact.volume) << c.name;
    const VolumeSamples s = sample_volume(*solid, smallest_extent(*solid) / 6);
    ASSERT_EQ(s.position.size(), s.volume.size());
    EXPECT_NEAR(total(s.volume), solid->volume(), 1e-12 * solid->volume()) << c.name;
    const test::Moments m = test::point_moments(s.position, s.volume);
    EXPECT_LT(test::centre_error(m, c.exact), 0.01) << c.name;
    EXPECT_LT(test::inertia_error(m, c.exact), 0.01) << c.name;
    for (const Eigen::Vector3d& x : s.position) ASSERT_TRUE(x.allFinite()) << c.name;
  }
}

// Without the second-moment map the one-point-per-cell quadrature misses each cell's own moment:
// a box n cells thick has (1 - 1/n^2) of its second moment, a 2.8 % softer inertia at n = 6.
TEST(GeomVolumeSampler, CellCentresAloneMissTheCellsOwnMoment) {
  const Eigen::Vector3d e(0.3, 0.12, 0.2);
  const auto box = make_box(e);
  VolumeSamplerOptions plain;
  plain.match_second_moments = false;
  const VolumeSamples s = sample_volume(*box, 0.02, plain);
  const test::Moments m = test::point_moments(s.position, s.volume);
  const test::Moments exact = test::box_moments(e);
  for (int a = 0; a < 3; ++a) {
    const double n = e[a] / 0.02;
    EXPECT_NEAR(m.second(a, a) / exact.second(a, a), 1 - 1 / (n * n), 1e-12) << a;
  }
}

// A box is tiled exactly by full cells: equal volumes, a lattice n x n x n of cell centres
// (before the map, which stretches it by n / sqrt(n^2 - 1) per axis).
TEST(GeomVolumeSampler, BoxIsTiledByFullCells) {
  const auto box = make_box({1.04, 0.56, 0.34});
  const Eigen::Vector3i n(10, 6, 3);  // round(extent / 0.1) cells per axis
  const Eigen::Vector3d h(0.104, 0.56 / 6, 0.34 / 3);
  for (bool map : {false, true}) {
    VolumeSamplerOptions o;
    o.match_second_moments = map;
    const VolumeSamples s = sample_volume(*box, 0.1, o);
    ASSERT_EQ(s.position.size(), static_cast<std::size_t>(n.prod()));
    EXPECT_NEAR((s.cell - h).norm(), 0.0, 1e-15);
    for (std::size_t i = 0; i < s.position.size(); ++i) {
      EXPECT_NEAR(s.volume[i], h.prod(), 1e-15);
      const Eigen::Vector3i ijk(i % n.x(), i / n.x() % n.y(), i / (n.x() * n.y()));
      for (int a = 0; a < 3; ++a) {
        const double stretch = map ? n[a] / std::sqrt(n[a] * n[a] - 1.0) : 1.0;
        const double cell_centre = (ijk[a] + 0.5 - 0.5 * n[a]) * h[a];
        ASSERT_NEAR(s.position[i][a], stretch * cell_centre, 1e-12) << i << " axis " << a;
      }
      ASSERT_TRUE(box->contains(s.position[i]));
    }
  }
}

// Cells mostly outside merge into a neighbour: no phyxel stands for less than min_fraction of
// a cell, and the volume is still the solid's.
TEST(GeomVolumeSampler, SmallCellsMergeIntoNeighbours) {
  const auto sphere = make_sphere(0.1);
  for (double f : {0.0, 0.25, 0.5}) {
    VolumeSamplerOptions o;
    o.min_fraction = f;
    const VolumeSamples s = sample_volume(*sphere, 0.2 / 7, o);
    const double cell = s.cell.prod(), scale = sphere->volume() / total(s.volume);
    EXPECT_NEAR(scale, 1.0, 1e-12);
    double smallest = INFINITY;
    for (double v : s.volume) smallest = std::min(smallest, v / cell);
    EXPECT_GE(smallest, f * (1 - 0.02)) << f;  // the 2 %: volumes rescaled to the exact one
    if (f == 0.0) {
      EXPECT_LT(smallest, 0.1);  // the sphere cuts some cells almost off
    }
  }
}

TEST(GeomVolumeSampler, DeterministicAndThreadIndependent) {
  const auto bunny = make_mesh_solid(load_mesh(test::bunny_path()), 0.35, "bunny.obj");
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const VolumeSamples one = sample_volume(*bunny, 0.025);
  omp_set_num_threads(2);
  const VolumeSamples two = sample_volume(*bunny, 0.025);
  omp_set_num_threads(5);
  const VolumeSamples five = sample_volume(*bunny, 0.025);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.position, two.position);
  EXPECT_EQ(one.volume, two.volume);
  EXPECT_EQ(one.position, five.position);
  EXPECT_EQ(one.volume, five.volume);
}

TEST(GeomVolumeSampler, BunnyPhyxelCountMatchesVolume) {
  const auto bunny = make_mesh_solid(load_mesh(test::bunny_path()), 0.35, "bunny.obj");
  const VolumeSamples s = sample_volume(*bunny, 0.015);
  // One phyxel per cell inside, plus the boundary cells more than a quarter inside: 11 % more
  // phyxels than volume / cell here (resource_estimate.h counts volume / spacing^3).
  const double cells = bunny->volume() / s.cell.prod();
  EXPECT_GE(s.position.size(), cells);
  EXPECT_LE(s.position.size(), 1.15 * cells);
}

TEST(GeomVolumeSampler, RejectsBadArguments) {
  const auto box = make_box({1.0, 1.0, 1.0});
  test::expect_input_error([&] { sample_volume(*box, 0.0); }, {"spacing"});
  test::expect_input_error([&] { sample_volume(*box, 1e-4); }, {"more than 2^31"});
}

}  // namespace
}  // namespace pba
