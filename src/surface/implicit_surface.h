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
  // Whether a point the filter leaves out (another, solid body) lies within its kernel of x:
  // only then can x be inside another body.
  bool foreign = false;
};

// Which points make the field. A solid body's surface is made of its own points only: two
// elastic bodies pressed together keep two surfaces that meet at a flattened contact (one
// field over both had a W-shaped crease across the contact plane, and splats scattered over
// it: the torn bridge of blobs_merge.toml). Points of other bodies join where they fuse
// (`set_fusing`: molten). `others` takes the points of every body but `body` (is a point inside
// another body?); body < 0 takes every point.
struct FieldFilter {
  int body = -1;
  bool others = false;
  static FieldFilter all() { return {}; }
  static FieldFilter own(int b) { return {b, false}; }
  static FieldFilter other_than(int b) { return {b, true}; }
};

class ImplicitSurface {
 public:
  // Per point: kernel radius h_j and surface radius r_j (the distance from the centroid of
  // the nearby points at which the surface lies). Positions are set by update().
  ImplicitSurface(std::vector<double> kernel_radius, std::vector<double> surface_radius);

  // Body of every point (default: all 0) and, per update, which points fuse with other bodies.
  void set_groups(std::vector<std::uint16_t> group);
  void set_fusing(std::vector<std::uint8_t> fusing) { fusing_ = std::move(fusing); }
  bool several_groups() const { return several_groups_; }
  void update(std::span<const Vec3> positions);
  void set_surface_radius(std::vector<double> r) { surface_radius_ = std::move(r); }
  // Sets the surface radii so that phi = 0 runs through the points `surface` (each evaluated in
  // the field of its group): from `start` (per field point), `steps` smoothed corrections
  // r_j += (kernel-weighted mean of phi at the surface points within h_j), each r_j kept within
  // [0.25, 2] times its start. So the surface passes through them locally, not only on
  // average. `positions` are those of the last update().
  void calibrate_surface_radius(const std::vector<double>& start, std::span<const Vec3> positions,
                                std::span<const Vec3> surface,
                                std::span<const std::uint16_t> surface_group, int steps);
  FieldSample evaluate(const Vec3& x, FieldFilter filter = {}) const;
  // Newton steps along the gradient onto phi = 0 (distance steps along `outward` where the
  // gradient turns away from it). Returns false (x unchanged) if the field is
  // undefined on the way or the iteration does not converge.
  bool project(Vec3& x, FieldSample* at = nullptr, FieldFilter filter = {}) const;

  double max_kernel_radius() const { return h_max_; }
  const std::vector<double>& kernel_radius() const { return kernel_radius_; }
  const PointHash& hash() const { return hash_; }

  std::uint16_t group(std::size_t j) const { return group_.empty() ? 0 : group_[j]; }
  // Whether point j makes the field under `f`.
  bool includes(std::uint32_t j, const FieldFilter& f) const {
    if (f.body < 0 || !several_groups_) return true;
    const bool same = group_[j] == f.body;
    return f.others ? !same : same || (!fusing_.empty() && fusing_[j]);
  }

 private:
  std::vector<double> kernel_radius_, surface_radius_;
  std::vector<std::uint16_t> group_;
  std::vector<std::uint8_t> fusing_;
  bool several_groups_ = false;
  // Per point: the kernel sum at its own position over all points, and over those of its
  // own field (own body and fusing points).
  std::vector<double> self_sum_, self_sum_own_;
  double h_max_ = 0;
  PointHash hash_;
};

}  // namespace pba
