// Mass moments for the sampling tests: the exact volume, centre and second moment of the
// primitives and of a closed mesh (as make_mesh_solid places it), and those of a set of
// phyxels, plus the inertia tensor and the comparisons the tests make.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "geometry/triangle_mesh.h"

namespace pba::test {

// Volume, centre and second moment C = integral of (x - c)(x - c)^T dV (per unit density).
struct Moments {
  double volume = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  // Inertia tensor per unit density: trace(C) 1 - C.
  Eigen::Matrix3d inertia() const { return second.trace() * Eigen::Matrix3d::Identity() - second; }
  // Root-mean-square distance from the centre: the length the centre's error is measured in.
  double gyration() const { return std::sqrt(second.trace() / volume); }
};

inline Moments diagonal_moments(double volume, double xx, double yy, double zz) {
  Moments m;
  m.volume = volume;
  m.second = volume * Eigen::Vector3d(xx, yy, zz).asDiagonal();
  return m;
}

inline Moments box_moments(const Eigen::Vector3d& e) {
  const Eigen::Vector3d s = e.cwiseProduct(e) / 12.0;
  return diagonal_moments(e.prod(), s.x(), s.y(), s.z());
}
inline Moments sphere_moments(double r) {
  return diagonal_moments(4.0 / 3.0 * std::numbers::pi * r * r * r, r * r / 5, r * r / 5,
                          r * r / 5);
}
inline Moments cylinder_moments(double r, double h) {  // axis y
  return diagonal_moments(std::numbers::pi * r * r * h, r * r / 4, h * h / 12, r * r / 4);
}
inline Moments torus_moments(double major, double minor) {  // in the xz plane
  const double pi = std::numbers::pi, side = (major * major + 0.75 * minor * minor) / 2;
  return diagonal_moments(2 * pi * pi * major * minor * minor, side, minor * minor / 4, side);
}
inline Moments capsule_moments(double r, double h) {  // axis y, h = cylindrical part
  const double pi = std::numbers::pi, vc = pi * r * r * h, vs = 4.0 / 3.0 * pi * r * r * r;
  // Each hemisphere's centroid lies 3r/8 beyond the end of the cylinder.
  const double yy = vc * h * h / 12 + vs * (h * h / 4 + 0.375 * h * r + r * r / 5);
  const double xx = vc * r * r / 4 + vs * r * r / 5;
  return diagonal_moments(vc + vs, xx / (vc + vs), yy / (vc + vs), xx / (vc + vs));
}

// A closed, consistently oriented mesh recentred on its bounding-box centre and scaled, as
// make_mesh_solid places it: sums over the tetrahedra (origin, triangle).
inline Moments mesh_moments(const TriangleMesh& mesh, double scale) {
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // about the origin
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = scale * (mesh.vertices[t[0]] - mid),
                          b = scale * (mesh.vertices[t[1]] - mid),
                          c = scale * (mesh.vertices[t[2]] - mid);
    const double v = a.dot(b.cross(c)) / 6;
    const Eigen::Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4;
    second +=
        v / 20 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (volume < 0) volume = -volume, first = -first, second = -second;  // inward triangles
  Moments m;
  m.volume = volume;
  m.centre = first / volume;
  m.second = second - volume * m.centre * m.centre.transpose();
  return m;
}

// The phyxels as point volumes.
inline Moments point_moments(const std::vector<Eigen::Vector3d>& x,
                             const std::vector<double>& volume) {
  Moments m;
  for (std::size_t i = 0; i < x.size(); ++i) m.volume += volume[i], m.centre += volume[i] * x[i];
  m.centre /= m.volume;
  for (std::size_t i = 0; i < x.size(); ++i)
    m.second += volume[i] * (x[i] - m.centre) * (x[i] - m.centre).transpose();
  return m;
}

// Largest deviation of an entry (a, b) of the phyxels' inertia tensor from the solid's, relative
// to sqrt(I_aa I_bb) of the solid (each moment relative to itself); and the centre's offset
// relative to the radius of gyration.
inline double inertia_error(const Moments& points, const Moments& solid) {
  const Eigen::Matrix3d d = points.inertia() - solid.inertia();
  const Eigen::Vector3d i = solid.inertia().diagonal();
  double e = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) e = std::max(e, std::abs(d(a, b)) / std::sqrt(i[a] * i[b]));
  return e;
}
inline double centre_error(const Moments& points, const Moments& solid) {
  return (points.centre - solid.centre).norm() / solid.gyration();
}

}  // namespace pba::test
