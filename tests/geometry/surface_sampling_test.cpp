// Poisson-disk surface samples of the primitives and a mesh: on the surface, unit outward
// normals, minimum distance, coverage, density, determinism.
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <functional>
#include <numbers>

#include "geometry/mesh_loader.h"
#include "geometry/solid.h"
#include "geometry_test_util.h"

namespace pba {
namespace {

using Eigen::Vector3d;
using Sdf = std::function<double(const Vector3d&)>;
constexpr double kPi = std::numbers::pi;

struct Case {
  const char* name;
  std::unique_ptr<Solid> solid;
  Sdf sdf;  // exact signed distance
  double area;
  bool smooth;  // normal = gradient of sdf everywhere (not a box)
};

std::vector<Case> cases() {
  std::vector<Case> c;
  const Vector3d h(0.4, 0.25, 0.15);
  c.push_back({"box", make_box(2.0 * h),
               [h](const Vector3d& p) {
                 const Vector3d q = p.cwiseAbs() - h;
                 return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
               },
               8.0 * (h.x() * h.y() + h.y() * h.z() + h.x() * h.z()), false});
  c.push_back({"sphere", make_sphere(0.3), [](const Vector3d& p) { return p.norm() - 0.3; },
               4.0 * kPi * 0.09, true});
  c.push_back({"cylinder", make_cylinder(0.2, 0.5),
               [](const Vector3d& p) {
                 const Eigen::Vector2d d(std::hypot(p.x(), p.z()) - 0.2, std::abs(p.y()) - 0.25);
                 return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
               },
               2.0 * kPi * 0.2 * 0.5 + 2.0 * kPi * 0.04, true});
  c.push_back(
      {"torus", make_torus(0.3, 0.1),
       [](const Vector3d& p) { return std::hypot(std::hypot(p.x(), p.z()) - 0.3, p.y()) - 0.1; },
       4.0 * kPi * kPi * 0.03, true});
  c.push_back({"capsule", make_capsule(0.15, 0.4),
               [](const Vector3d& p) {
                 return (p - Vector3d(0.0, std::clamp(p.y(), -0.2, 0.2), 0.0)).norm() - 0.15;
               },
               2.0 * kPi * 0.15 * 0.4 + 4.0 * kPi * 0.0225, true});
  return c;
}

double min_pairwise_distance(const std::vector<SurfacePoint>& s) {
  double best = INFINITY;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      best = std::min(best, (s[i].position - s[j].position).squaredNorm());
  return std::sqrt(best);
}

// Largest distance from a point of `probe` to its nearest point of `samples`.
double coverage_radius(const std::vector<SurfacePoint>& samples,
                       const std::vector<SurfacePoint>& probe) {
  double worst = 0.0;
  for (const SurfacePoint& q : probe) {
    double best = INFINITY;
    for (const SurfacePoint& s : samples)
      best = std::min(best, (s.position - q.position).squaredNorm());
    worst = std::max(worst, best);
  }
  return std::sqrt(worst);
}

TEST(GeomSurfaceSampling, PrimitivesOnSurfaceOutwardBlueNoise) {
  const double spacing = 0.03;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const std::vector<SurfacePoint> s = c.solid->sample_surface(spacing, 42);
    ASSERT_FALSE(s.empty());
    for (const SurfacePoint& p : s) {
      ASSERT_LT(std::abs(c.sdf(p.position)), 1e-9) << p.position.transpose();
      ASSERT_NEAR(p.normal.norm(), 1.0, 1e-12);
      ASSERT_FALSE(c.solid->contains(p.position + 1e-6 * p.normal)) << p.position.transpose();
      ASSERT_TRUE(c.solid->contains(p.position - 1e-6 * p.normal)) << p.position.transpose();
      ASSERT_FALSE(p.has_color);
      if (c.smooth) {
        const double e = 1e-6;
        Vector3d g;
        for (int a = 0; a < 3; ++a)
          g[a] = (c.sdf(p.position + e * Vector3d::Unit(a)) -
                  c.sdf(p.position - e * Vector3d::Unit(a))) /
                 (2.0 * e);
        ASSERT_GT(g.normalized().dot(p.normal), 0.9999) << p.position.transpose();
      }
    }
    // Poisson disk: no two closer than the spacing.
    EXPECT_GE(min_pairwise_distance(s), spacing * (1.0 - 1e-12));
    // Coverage: a dense independent sample set is everywhere within 1.5 spacing.
    const std::vector<SurfacePoint> probe = c.solid->sample_surface(spacing / 4.0, 7);
    EXPECT_LT(coverage_radius(s, probe), 1.5 * spacing);
    // Density of random sequential adsorption: about 0.70 / spacing^2.
    const double density = s.size() * spacing * spacing / c.area;
    EXPECT_GT(density, 0.60);
    EXPECT_LT(density, 0.80);
  }
}

TEST(GeomSurfaceSampling, DeterministicAndSeedDependent) {
  const auto torus = make_torus(0.3, 0.1);
  const auto a = torus->sample_surface(0.02, 5), b = torus->sample_surface(0.02, 5);
  const auto c = torus->sample_surface(0.02, 6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].position, b[i].position);
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a[i].position != c[i].position;
  EXPECT_TRUE(differs);
}

// Distance from p to triangle (a, b, c).
double point_triangle_distance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                               const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a).normalized();
  const Vector3d q = p - n.dot(p - a) * n;  // projection on the plane
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return std::abs(n.dot(p - a));
  auto segment = [&](const Vector3d& u, const Vector3d& v) {
    const double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

TEST(GeomSurfaceSampling, BunnySamplesOnSurfaceWithOutwardNormals) {
  TriangleMesh mesh = load_mesh(test::bunny_path());
  const auto bunny = make_mesh_solid(mesh, 1.0, "bunny.obj");
  const double spacing = 0.02;
  const std::vector<SurfacePoint> s = bunny->sample_surface(spacing, 3);
  // Surface area of the mesh, for the density.
  double area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                      .norm();
  const double density = s.size() * spacing * spacing / area;
  EXPECT_GT(density, 0.60);
  EXPECT_LT(density, 0.80);
  EXPECT_GE(min_pairwise_distance(s), spacing * (1.0 - 1e-12));
  // The asset is already centred, so make_mesh_solid left its coordinates unchanged.
  int outward = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const SurfacePoint& p = s[i];
    ASSERT_NEAR(p.normal.norm(), 1.0, 1e-12);
    outward += !bunny->contains(p.position + 1e-4 * p.normal) &&
               bunny->contains(p.position - 1e-4 * p.normal);
    if (i % 10 != 0) continue;
    double d = INFINITY;
    for (const Eigen::Vector3i& t : mesh.triangles)
      d = std::min(d, point_triangle_distance(p.position, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                              mesh.vertices[t[2]]));
    ASSERT_LT(d, 1e-12);
  }
  EXPECT_GT(outward, 0.99 * s.size());
}

TEST(GeomSurfaceSampling, MeshColoursInterpolated) {
  const auto cube = make_mesh_solid(load_mesh(test::geometry_data("cube_ascii.ply")), 1.0);
  const std::vector<SurfacePoint> s = cube->sample_surface(0.05, 1);
  ASSERT_FALSE(s.empty());
  for (const SurfacePoint& p : s) {
    ASSERT_TRUE(p.has_color);
    ASSERT_TRUE((p.color.array() >= 0.0f).all() && (p.color.array() <= 1.0f).all());
    // Vertex 6 (0.5, 0.5, 0.5) is white: nearby samples are nearly white.
    if ((p.position - Vector3d(0.5, 0.5, 0.5)).norm() < 0.05) {
      EXPECT_GT(p.color.minCoeff(), 0.85f) << p.position.transpose();
    }
  }
}

}  // namespace
}  // namespace pba
