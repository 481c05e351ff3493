#include "geometry/winding_number.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <random>

#include "geometry/inside_grid.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_loader.h"
#include "geometry/solid.h"
#include "geometry_test_util.h"

namespace pba {
namespace {

// Brute force: every triangle's solid angle (Van Oosterom & Strackee), no hierarchy.
double brute_force_winding(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double total = 0.0;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p,
                          c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    total += 2.0 * std::atan2(a.dot(b.cross(c)),
                              la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return total / (4.0 * std::numbers::pi);
}

TEST(GeomWinding, AgreesWithAnalyticSphereAwayFromSurface) {
  const double radius = 0.5;
  const TriangleMesh sphere = test::make_uv_sphere(radius, 31, 64);  // 3968 triangles
  validate_solid_mesh(sphere, "uv_sphere");
  const WindingNumber winding(sphere);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  int tested = 0;
  while (tested < 3000) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const double r = p.norm();
    if (std::abs(r - radius) < 0.02) continue;  // chord error of the mesh is < 0.0013
    ++tested;
    const double w = winding(p);
    EXPECT_NEAR(w, r < radius ? 1.0 : 0.0, 1e-9) << p.transpose();
  }
}

TEST(GeomWinding, HierarchyMatchesBruteForceNearTheSurface) {
  const TriangleMesh bunny = load_mesh(test::bunny_path());
  const WindingNumber winding(bunny);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(bunny.vertices.size()) - 1);
  std::normal_distribution<double> n(0.0, 0.01);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = bunny.vertices[pick(rng)] + Eigen::Vector3d(n(rng), n(rng), n(rng));
    EXPECT_NEAR(winding(p), brute_force_winding(bunny, p), 1e-9) << p.transpose();
  }
}

// The grid shortcut must never change an answer: compare against the bare winding number on
// random points of the bounds and on points close to the surface.
TEST(GeomWinding, GridAcceleratedContainsMatchesWindingNumber) {
  const TriangleMesh bunny = load_mesh(test::bunny_path());  // already centred, scale 1
  const WindingNumber winding(bunny);
  const InsideGrid grid(bunny, winding);
  EXPECT_GT(grid.surface_fraction(), 0.0);
  EXPECT_LT(grid.surface_fraction(), 0.2);
  const auto solid = make_mesh_solid(bunny, 1.0, "bunny.obj");
  const Aabb b = solid->bounds();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(bunny.vertices.size()) - 1);
  std::normal_distribution<double> n(0.0, 0.005);
  int inside = 0, classified = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p =
        i % 2 == 0
            ? Eigen::Vector3d(b.min +
                              (b.max - b.min).cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))))
            : Eigen::Vector3d(bunny.vertices[pick(rng)] + Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const bool expected = winding(p) > 0.5;
    ASSERT_EQ(solid->contains(p), expected) << p.transpose();
    inside += expected;
    classified += grid.classify(p) != InsideGrid::kSurface;
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(classified, 5000);  // the grid answers most of the uniform points
}

}  // namespace
}  // namespace pba
