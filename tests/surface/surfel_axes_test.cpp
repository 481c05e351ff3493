// Curvature-limited splat axes (surface/surfels.h): on a cylinder the axis across the curved
// direction is shortened to √(2·tolerance·r·R), the one along the cylinder keeps r; flat and
// concave surfaces keep round splats of radius r.
#include <gtest/gtest.h>

#include <cmath>

#include "surface/surfels.h"

namespace pba {
namespace {

struct Patch {
  std::vector<Vec3> centers, normals;
};

// A cylinder of radius R about z, sampled every `h` around and along; normals out (or in).
Patch cylinder(double radius, double h, bool inward) {
  Patch p;
  const int around = static_cast<int>(std::round(2 * M_PI * radius / h));
  for (int i = 0; i < around; ++i)
    for (int k = 0; k < 20; ++k) {
      const double phi = 2 * M_PI * i / around;
      const Vec3 n(std::cos(phi), std::sin(phi), 0);
      p.centers.push_back(radius * n + Vec3(0, 0, k * h));
      p.normals.push_back(inward ? Vec3(-n) : n);
    }
  return p;
}

struct Axes {
  std::vector<Vec3> u, v;
  std::vector<double> r;
};

Axes axes_of(const Patch& p, const CurvatureLimit& limit) {
  Axes a;
  a.r = coverage_radii(p.centers);
  curvature_limited_axes(p.centers, p.normals, a.r, limit, a.u, a.v);
  return a;
}

// Away from the cylinder's ends: a full neighbourhood.
bool middle(const Vec3& c, double h) {
  return c.z() > 4 * h && c.z() < 15 * h;
}

TEST(SurfelAxes, CylinderSplatsAreShortAcrossTheCurvatureOnly) {
  const double R = 0.05, h = 0.005;
  const Patch p = cylinder(R, h, false);
  const CurvatureLimit limit;
  const Axes a = axes_of(p, limit);
  int checked = 0;
  for (std::size_t s = 0; s < p.centers.size(); ++s) {
    if (!middle(p.centers[s], h)) continue;
    const double r = a.r[s];
    const Vec3 &u = a.u[s], &v = a.v[s];
    EXPECT_GT(u.cross(v).dot(p.normals[s]), 0) << s;  // still facing out
    // The short axis (ascending curvature: u is along z, v around).
    const Vec3& along = u.norm() < v.norm() ? v : u;
    const Vec3& around = u.norm() < v.norm() ? u : v;
    const double expected =
        std::clamp(std::sqrt(2 * limit.tolerance * r * R), limit.min_fraction * r, r);
    ASSERT_LT(expected, 0.95 * r) << "the case must shorten an axis";
    EXPECT_NEAR(around.norm(), expected, 0.1 * expected) << s;
    EXPECT_NEAR(along.norm(), r, 1e-9) << s;
    EXPECT_LT(std::abs(around.normalized().z()), 0.1) << s;  // across the curvature
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

TEST(SurfelAxes, FlatAndConcaveSurfacesKeepRoundSplats) {
  const double h = 0.005;
  Patch plane;
  for (int i = 0; i < 20; ++i)
    for (int k = 0; k < 20; ++k) {
      plane.centers.emplace_back(i * h, k * h, 0);
      plane.normals.emplace_back(0, 0, 1);
    }
  for (const Patch& p : {plane, cylinder(0.03, h, true)}) {
    const Axes a = axes_of(p, CurvatureLimit{});
    for (std::size_t s = 0; s < p.centers.size(); ++s) {
      EXPECT_NEAR(a.u[s].norm(), a.r[s], 1e-9);
      EXPECT_NEAR(a.v[s].norm(), a.r[s], 1e-9);
      EXPECT_NEAR(a.u[s].dot(a.v[s]), 0, 1e-12);
      EXPECT_GT(a.u[s].cross(a.v[s]).dot(p.normals[s]), 0);
    }
  }
}

}  // namespace
}  // namespace pba
