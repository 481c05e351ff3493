#include "surface/surfels.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "util/point_index.h"

namespace pba {

void tangent_axes(const Vec3& n, double r, Vec3* u, Vec3* v) {
  // Pick the world axis least aligned with n to build a stable frame.
  const Vec3 helper = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t = n.cross(helper).normalized();
  *u = r * t;
  *v = r * n.cross(t);  // u x v = r^2 (t x (n x t)) = r^2 n
}

Eigen::Vector3f clip_line(const Vec3& c, const Vec3& u, const Vec3& v, const Vec3& m, double h) {
  return Eigen::Vector3d(m.dot(u), m.dot(v), h - m.dot(c)).cast<float>();
}

std::vector<double> coverage_radii(const std::vector<Vec3>& centers, int rank, double factor) {
  std::vector<double> r(centers.size(), 0.0);
  if (centers.size() < 2) return r;
  PointIndex index(centers);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(centers.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < n; ++s) {
    const std::vector<double> d = index.nearest_distances(centers[s], rank, s);
    r[s] = factor * d.back();
  }
  return r;
}

namespace {

// Least-squares shape operator S (2×2 symmetric, tangent frame t1, t2 of n) with
// P(n_j − n) ≈ S · P(x_j − x) over the neighbours.
Eigen::Matrix2d shape_operator(const Vec3& x, const Vec3& n, const Vec3& t1, const Vec3& t2,
                               const std::vector<Vec3>& centers, const std::vector<Vec3>& normals,
                               const std::vector<std::uint32_t>& neighbours) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int used = 0;
  for (std::uint32_t j : neighbours) {
    if (normals[j].dot(n) < 0.5) continue;  // across a crease: not this smooth surface
    const Vec3 dx = centers[j] - x, dn = normals[j] - n;
    const double a1 = dx.dot(t1), a2 = dx.dot(t2);
    // Unknowns (S11, S12, S22): dn·t1 = S11 a1 + S12 a2, dn·t2 = S12 a1 + S22 a2.
    const Eigen::Vector3d r1(a1, a2, 0), r2(0, a1, a2);
    ata += r1 * r1.transpose() + r2 * r2.transpose();
    atb += r1 * dn.dot(t1) + r2 * dn.dot(t2);
    ++used;
  }
  if (used < 3 || std::abs(ata.determinant()) < 1e-30) return Eigen::Matrix2d::Zero();
  const Eigen::Vector3d k = ata.ldlt().solve(atb);
  Eigen::Matrix2d shape;
  shape << k(0), k(1), k(1), k(2);
  return shape;
}

// A clip line's direction in the splat's unit axes (|u| = lu, |v| = lv).
Eigen::Vector2d line_direction(const Eigen::Vector3f& l, double lu, double lv) {
  return Eigen::Vector2d(l.x() / lu, l.y() / lv).normalized();
}

// Whether unit direction d (in the unit axes) lies more than 60° from every line in `lines`.
bool apart_from_lines(const ClipLines& lines, const Eigen::Vector2d& d, double lu, double lv) {
  for (const Eigen::Vector3f& l : lines)
    if (!l.head<2>().isZero() && line_direction(l, lu, lv).dot(d) > 0.5) return false;
  return true;
}

// The first slot of `lines` without a line, or -1.
int free_slot(const ClipLines& lines) {
  for (int j = 0; j < 2; ++j)
    if (lines[j].head<2>().isZero()) return j;
  return -1;
}

}  // namespace

void curvature_limited_axes(const std::vector<Vec3>& centers, const std::vector<Vec3>& normals,
                            const std::vector<double>& radii, const CurvatureLimit& limit,
                            std::vector<Vec3>& axis_u, std::vector<Vec3>& axis_v,
                            std::vector<double>* inset) {
  const std::size_t n = centers.size();
  if (inset) inset->assign(n, 0.0);
  axis_u.assign(n, Vec3::Zero());
  axis_v.assign(n, Vec3::Zero());
  const PointIndex index(centers);
#pragma omp parallel
  {
    std::vector<std::uint32_t> neighbours;
#pragma omp for schedule(static)
    for (std::ptrdiff_t ps = 0; ps < static_cast<std::ptrdiff_t>(n); ++ps) {
      const auto s = static_cast<std::size_t>(ps);
      const double r = radii[s];
      Vec3 t1, t2;
      tangent_axes(normals[s], 1.0, &t1, &t2);
      index.within(centers[s], r, s, neighbours);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(
          shape_operator(centers[s], normals[s], t1, t2, centers, normals, neighbours));
      // Principal directions e0, e1 (orthonormal, ascending curvature) in 3D; cross(e0, e1) = ±n.
      const Eigen::Matrix2d e = eig.eigenvectors();
      Vec3 d0 = e(0, 0) * t1 + e(1, 0) * t2, d1 = e(0, 1) * t1 + e(1, 1) * t2;
      if (d0.cross(d1).dot(normals[s]) < 0) d1 = -d1;
      double axis[2], rim = 0.0;
      for (int k = 0; k < 2; ++k) {
        const double kappa = eig.eigenvalues()(k);
        const double limited = kappa > 0 ? std::sqrt(2 * limit.tolerance * r / kappa) : r;
        axis[k] = std::clamp(limited, limit.min_fraction * r, r);
        if (kappa > 0) rim = std::max(rim, axis[k] * axis[k] * kappa / 2);
      }
      if (inset) (*inset)[s] = limit.inset * rim;
      axis_u[s] = axis[0] * d0;
      axis_v[s] = axis[1] * d1;
    }
  }
}

void add_rim_clip_lines(const std::vector<Vec3>& points, const std::vector<Vec3>& axis_u,
                        const std::vector<Vec3>& axis_v, const std::vector<double>& radii,
                        const RimClip& rim, std::vector<ClipLines>& clip) {
  constexpr int kDirections = 32;
  const PointIndex index(points);
#pragma omp parallel
  {
    std::vector<std::uint32_t> neighbours;
#pragma omp for schedule(static)
    for (std::ptrdiff_t ps = 0; ps < static_cast<std::ptrdiff_t>(points.size()); ++ps) {
      const auto s = static_cast<std::size_t>(ps);
      ClipLines& lines = clip[s];
      const double lu = axis_u[s].norm(), lv = axis_v[s].norm(), r = radii[s];
      if (lu <= 0 || lv <= 0) continue;
      const Vec3 eu = axis_u[s] / lu, ev = axis_v[s] / lv;
      if (free_slot(lines) < 0) continue;
      index.within(points[s], rim.reach * r, s, neighbours);
      for (int slot = free_slot(lines); slot >= 0; slot = free_slot(lines)) {
        // The direction d (in the unit axes) that cuts deepest into the ellipse.
        double best_cut = rim.min_cut * r, best_h = 0;
        Eigen::Vector2d best = Eigen::Vector2d::Zero();
        for (int k = 0; k < kDirections; ++k) {
          const double a = 2 * std::numbers::pi * k / kDirections;
          const Eigen::Vector2d d(std::cos(a), std::sin(a));
          if (!apart_from_lines(lines, d, lu, lv)) continue;
          const Vec3 m = d.x() * eu + d.y() * ev;
          double h = 0;
          for (std::uint32_t j : neighbours) h = std::max(h, m.dot(points[j] - points[s]));
          const double cut = std::hypot(d.x() * lu, d.y() * lv) - h;
          if (cut > best_cut) best_cut = cut, best_h = h, best = d;
        }
        if (best.isZero()) break;
        // m·x <= m·p + h in the splat's (s, t): m·u = d.x·|u|, m·v = d.y·|v|, and m lies in
        // the tangent plane, so m·centre = m·p.
        lines[slot] = Eigen::Vector3d(best.x() * lu, best.y() * lv, best_h).cast<float>();
      }
    }
  }
}

void add_face_clip_lines(const Vec3& c, const Vec3& u, const Vec3& v, double r,
                         const std::vector<ClipPlane>& faces, const FaceClip& face,
                         ClipLines& lines) {
  const double lu = u.norm(), lv = v.norm();
  if (lu <= 0 || lv <= 0) return;
  std::vector<std::pair<double, Eigen::Vector3f>> cuts;  // (how far it stands out, line)
  for (const ClipPlane& f : faces) {
    const Eigen::Vector3f l = clip_line(c, u, v, f.m, f.h + face.offset * r);
    // The ellipse reaches √(a² + b²) along m from its centre, the line lies c from it.
    const double out = std::hypot(l.x(), l.y()) - l.z();
    if (out > face.min_cut * r) cuts.push_back({out, l});
  }
  std::sort(cuts.begin(), cuts.end(),
            [](const auto& x, const auto& y) { return x.first > y.first; });
  for (const auto& [out, line] : cuts) {
    const int slot = free_slot(lines);
    if (slot < 0) return;
    if (apart_from_lines(lines, line_direction(line, lu, lv), lu, lv)) lines[slot] = line;
  }
}

}  // namespace pba
