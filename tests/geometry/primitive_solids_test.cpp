#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "geometry/solid.h"
#include "geometry_test_util.h"

namespace pba {
namespace {

constexpr double kPi = std::numbers::pi;

// Volume by Monte Carlo of contains() over the bounds, compared within 4 standard errors.
void expect_monte_carlo_volume(const Solid& solid, std::uint64_t seed) {
  const Aabb b = solid.bounds();
  const double box_volume = (b.max - b.min).prod();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 100000;
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d t(u(rng), u(rng), u(rng));
    inside += solid.contains(b.min + (b.max - b.min).cwiseProduct(t));
  }
  const double p = static_cast<double>(inside) / n;
  const double sigma = box_volume * std::sqrt(p * (1.0 - p) / n);
  EXPECT_NEAR(p * box_volume, solid.volume(), 4.0 * sigma);
}

TEST(GeomPrimitive, AnalyticVolumes) {
  EXPECT_DOUBLE_EQ(make_box({1.0, 2.0, 3.0})->volume(), 6.0);
  EXPECT_DOUBLE_EQ(make_sphere(0.5)->volume(), 4.0 / 3.0 * kPi * 0.125);
  EXPECT_DOUBLE_EQ(make_cylinder(0.5, 2.0)->volume(), kPi * 0.25 * 2.0);
  EXPECT_DOUBLE_EQ(make_torus(1.0, 0.25)->volume(), 2.0 * kPi * kPi * 0.0625);
  EXPECT_DOUBLE_EQ(make_capsule(0.5, 1.0)->volume(), kPi * 0.25 * 1.0 + 4.0 / 3.0 * kPi * 0.125);
}

TEST(GeomPrimitive, VolumesMatchMonteCarloOfContains) {
  expect_monte_carlo_volume(*make_box({1.0, 0.5, 0.25}), 1);
  expect_monte_carlo_volume(*make_sphere(0.4), 2);
  expect_monte_carlo_volume(*make_cylinder(0.3, 1.2), 3);
  expect_monte_carlo_volume(*make_torus(0.6, 0.2), 4);
  expect_monte_carlo_volume(*make_capsule(0.25, 0.7), 5);
}

TEST(GeomPrimitive, BoundsAndContains) {
  const auto torus = make_torus(1.0, 0.25);
  EXPECT_EQ(torus->bounds().max, Eigen::Vector3d(1.25, 0.25, 1.25));
  EXPECT_TRUE(torus->contains({1.0, 0.0, 0.0}));
  EXPECT_TRUE(torus->contains({0.0, 0.2, -1.0}));
  EXPECT_FALSE(torus->contains({0.0, 0.0, 0.0}));
  const auto capsule = make_capsule(0.5, 1.0);
  EXPECT_EQ(capsule->bounds().max, Eigen::Vector3d(0.5, 1.0, 0.5));
  EXPECT_TRUE(capsule->contains({0.0, 0.99, 0.0}));
  EXPECT_FALSE(capsule->contains({0.45, 0.95, 0.0}));
  const auto cylinder = make_cylinder(0.5, 1.0);
  EXPECT_FALSE(cylinder->contains({0.45, 0.0, 0.45}));
  EXPECT_TRUE(cylinder->contains({0.3, 0.49, 0.3}));
}

TEST(GeomPrimitive, SharpEdgesOfBoxAndCylinder) {
  using V = Eigen::Vector3d;
  const auto box = make_box({2.0, 1.0, 0.5});                       // half extents 1, 0.5, 0.25
  const V up(0, 1, 0);                                              // the top face y = 0.5
  EXPECT_TRUE(box->sharp_edges({0.0, 0.5, 0.0}, up, 0.1).empty());  // mid-face
  const auto edge = box->sharp_edges({0.95, 0.5, 0.0}, up, 0.1);    // near the x = 1 face
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_EQ(edge[0].m, V(1, 0, 0));
  EXPECT_EQ(edge[0].h, 1.0);
  const auto corner = box->sharp_edges({-0.95, 0.5, -0.2}, up, 0.1);  // near x = -1, z = -0.25
  ASSERT_EQ(corner.size(), 2u);
  EXPECT_EQ(corner[0].m, V(-1, 0, 0));
  EXPECT_EQ(corner[1].m, V(0, 0, -1));
  EXPECT_EQ(corner[1].h, 0.25);
  EXPECT_TRUE(box->sharp_edges({0.85, 0.5, 0.0}, up, 0.1).empty());  // beyond reach

  const auto cylinder = make_cylinder(0.5, 1.0);
  const auto side = cylinder->sharp_edges({0.5, -0.45, 0.0}, V(1, 0, 0), 0.1);
  ASSERT_EQ(side.size(), 1u);
  EXPECT_EQ(side[0].m, V(0, -1, 0));
  EXPECT_EQ(side[0].h, 0.5);
  const auto cap = cylinder->sharp_edges({0.0, 0.5, 0.45}, up, 0.1);
  ASSERT_EQ(cap.size(), 1u);
  EXPECT_NEAR((cap[0].m - V(0, 0, 1)).norm(), 0.0, 1e-15);
  EXPECT_TRUE(cylinder->sharp_edges({0.0, 0.5, 0.3}, up, 0.1).empty());
  EXPECT_TRUE(make_sphere(0.5)->sharp_edges({0.5, 0, 0}, V(1, 0, 0), 0.1).empty());
}

TEST(GeomPrimitive, RejectsBadDimensions) {
  test::expect_input_error([] { make_sphere(-1.0); }, {"sphere radius", "positive"});
  test::expect_input_error([] { make_box({1.0, 0.0, 1.0}); }, {"box extent"});
  test::expect_input_error([] { make_torus(0.2, 0.5); }, {"minor radius", "smaller"});
  test::expect_input_error([] { make_cylinder(1.0, NAN); }, {"cylinder height"});
}

}  // namespace
}  // namespace pba
