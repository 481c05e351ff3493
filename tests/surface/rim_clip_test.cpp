// Clip lines along thin rims (surface/surfels.h, add_rim_clip_lines): on a thin sheet folded
// round a rim (an ear's edge) the splats near the rim are cut at the rim's outermost point and
// keep the sheet on this side of it; a flat plane and a sphere many radii across get no line.
#include <gtest/gtest.h>

#include <cmath>

#include "surface/surfels.h"

namespace pba {
namespace {

struct Patch {
  std::vector<Vec3> points, normals;
};

// A sheet of half thickness a in z, over x in [−L, 0] and y in [0, W), closed at x = 0 by a
// half cylinder of radius a (its outermost points at x = a); sampled every h.
Patch folded_sheet(double a, double h, double length, double width) {
  Patch p;
  const int along = static_cast<int>(std::round(length / h));
  for (int iy = 0; iy * h < width; ++iy) {
    const double y = iy * h;
    for (int ix = -along; ix <= 0; ++ix)
      for (double side : {-1.0, 1.0}) {
        p.points.emplace_back(ix * h, y, side * a);
        p.normals.emplace_back(0, 0, side);
      }
    const int around = std::max(2, static_cast<int>(std::round(M_PI * a / h)));
    for (int i = 1; i < around; ++i) {
      const double phi = -M_PI / 2 + M_PI * i / around;
      const Vec3 n(std::cos(phi), 0, std::sin(phi));
      p.points.push_back(Vec3(0, y, 0) + a * n);
      p.normals.push_back(n);
    }
  }
  return p;
}

struct Splats {
  std::vector<Vec3> u, v;
  std::vector<double> r;
  std::vector<ClipLines> clip;
};

Splats rim_clipped(const Patch& p) {
  Splats s;
  s.r = coverage_radii(p.points);
  curvature_limited_axes(p.points, p.normals, s.r, CurvatureLimit{}, s.u, s.v);
  s.clip.assign(p.points.size(), ClipLines{Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()});
  add_rim_clip_lines(p.points, s.u, s.v, s.r, RimClip{}, s.clip);
  return s;
}

bool kept(const ClipLines& clip, double s, double t) {
  for (const Eigen::Vector3f& l : clip)
    if (l.x() * s + l.y() * t > l.z() + 1e-6) return false;
  return true;
}

bool clipped(const ClipLines& clip) {
  return !clip[0].head<2>().isZero() || !clip[1].head<2>().isZero();
}

TEST(RimClip, SplatsOnAFoldedSheetStopAtItsRim) {
  const double a = 0.0015, h = 0.005, length = 0.1, width = 0.1;
  const Patch p = folded_sheet(a, h, length, width);
  const Splats s = rim_clipped(p);
  int near_rim = 0, far_from_rim = 0;
  for (std::size_t k = 0; k < p.points.size(); ++k) {
    const Vec3& x = p.points[k];
    // Away from the sheet's other three edges, on its flat sides.
    if (x.y() < 4 * h || x.y() > width - 5 * h || x.x() < -length + 4 * h) continue;
    if (std::abs(p.normals[k].z()) < 0.99) continue;
    const double r = s.r[k];
    if (x.x() < -2 * r) {  // far from the rim: nothing to cut
      EXPECT_FALSE(clipped(s.clip[k])) << k;
      ++far_from_rim;
      continue;
    }
    if (x.x() > -0.8 * r) {
      EXPECT_TRUE(clipped(s.clip[k])) << k;
      ++near_rim;
    }
    // Every point of the ellipse past the rim's outermost point is cut, every point over the
    // sheet (x <= 0) kept.
    for (int i = -10; i <= 10; ++i)
      for (int j = -10; j <= 10; ++j) {
        const double ps = i / 10.0, pt = j / 10.0;
        if (ps * ps + pt * pt > 1) continue;
        const double wx = (x + ps * s.u[k] + pt * s.v[k]).x();
        if (wx > a + 1e-4) {
          EXPECT_FALSE(kept(s.clip[k], ps, pt)) << k << " " << x.transpose() << " " << wx;
        } else if (wx <= 0) {
          EXPECT_TRUE(kept(s.clip[k], ps, pt)) << k << " " << x.transpose() << " " << wx;
        }
      }
  }
  EXPECT_GT(near_rim, 20);
  EXPECT_GT(far_from_rim, 100);
}

TEST(RimClip, FlatAndGentlyCurvedSurfacesGetNoLine) {
  const double h = 0.005;
  Patch plane, sphere;
  for (int i = 0; i < 20; ++i)
    for (int k = 0; k < 20; ++k) {
      plane.points.emplace_back(i * h, k * h, 0);
      plane.normals.emplace_back(0, 0, 1);
    }
  const double R = 0.05;  // a Fibonacci sphere at spacing about h
  const int n = static_cast<int>(4 * M_PI * R * R / (h * h));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, rho = std::sqrt(1 - z * z);
    const double phi = i * M_PI * (3 - std::sqrt(5.0));
    const Vec3 d(rho * std::cos(phi), rho * std::sin(phi), z);
    sphere.points.push_back(R * d);
    sphere.normals.push_back(d);
  }
  const Splats s = rim_clipped(sphere);
  for (std::size_t k = 0; k < sphere.points.size(); ++k) EXPECT_FALSE(clipped(s.clip[k])) << k;
  // The plane's splats at its border reach past its last points: those are cut, the inner
  // ones not.
  const Splats f = rim_clipped(plane);
  int inner = 0;
  for (std::size_t k = 0; k < plane.points.size(); ++k) {
    const Vec3& x = plane.points[k];
    const double m = 3 * f.r[k];
    if (x.x() < m || x.y() < m || x.x() > 19 * h - m || x.y() > 19 * h - m) continue;
    EXPECT_FALSE(clipped(f.clip[k])) << k;
    ++inner;
  }
  EXPECT_GT(inner, 10);
}

}  // namespace
}  // namespace pba
