// Implicit surface of a phyxel cloud: the smoothed distance of Zhu and Bridson (2005),
//   phi(x) = |x - xbar(x)| - rbar(x),  xbar = sum_j w_j x_j / sum_j w_j,  rbar likewise of r_j,
//   w_j = (1 - |x - x_j|^2 / h_j^2)^3,
// negative inside, zero on the surface, about a distance outside. It is normalised by the
// kernel sum, so stretching or compressing the phyxel cloud does not move the surface the way
// a plain density field would. Evaluated with a spatial hash over the current positions.
#pragma once

#include <vector>

#include "sim/point_hash.h"

namespace pba {

struct FieldSample {
  bool defined = false;  // false where no phyxel support reaches x
  double value = 0;      // phi(x), m
  Vec3 gradient = Vec3::Zero();
  double depth = 0;  // |x - xbar| / rbar: 1 on the surface, 0 deep inside
  // (x - xbar) / |x - xbar|: points out of the material even where the exact gradient does not
  // (where xbar moves faster than x, in sparse or concave regions): used to orient normals.
  Vec3 outward = Vec3::Zero();
  double weight = 0;  // kernel sum sum_j w_j: about half the interior value on the surface
  // weight / (largest kernel sum at the position of a point within reach): about 1 inside and
  // half that on the surface whatever the local density (a compressed puddle, a stretched
  // sheet): what decides "inside".
  double fill = 0;
};

class ImplicitSurface {
 public:
  // Per point: kernel radius h_j and surface radius r_j (the distance from the centroid of
  // the nearby points at which the surface lies). Positions are set by update().
  ImplicitSurface(std::vector<double> kernel_radius, std::vector<double> surface_radius);

  void update(std::span<const Vec3> positions);
  void set_surface_radius(std::vector<double> r) { surface_radius_ = std::move(r); }
  FieldSample evaluate(const Vec3& x) const;
  // Newton steps along the gradient onto phi = 0 (distance steps along `outward` where the
  // gradient turns away from it). Returns false (x unchanged) if the field is
  // undefined on the way or the iteration does not converge.
  bool project(Vec3& x, FieldSample* at = nullptr) const;

  double max_kernel_radius() const { return h_max_; }
  const std::vector<double>& kernel_radius() const { return kernel_radius_; }
  const PointHash& hash() const { return hash_; }

 private:
  std::vector<double> kernel_radius_, surface_radius_;
  std::vector<double> self_sum_;  // per point: the kernel sum at its own position
  double h_max_ = 0;
  PointHash hash_;
};

}  // namespace pba
