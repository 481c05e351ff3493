// Two elastic (solid) blobs pressed together and flattened against each other (phyxels moved
// by hand with a known map): they touch, they do not fuse. Each must keep its own surface,
// flattened at the contact: no implicit bridge across the contact plane (one field over both
// bodies had a crease there and splats scattered over it: blobs_merge.toml), no surfel of one
// blob inside the other. Measured against the exact deformed surface of each blob.
#include <gtest/gtest.h>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

constexpr double kRadius = 0.08, kSpacing = 0.02, kStart = 0.12;
// Pressed: the centres at -/+ kPressed, the caps beyond the contact plane x = 0 squashed
// behind it by x -> x - a (x - x0)^2 for x > x0 (left blob; mirrored for the right one).
constexpr double kPressed = 0.072, kX0 = -0.03;

// The squash of the left blob centred at `centre`.
struct Squash {
  double a = 0;  // a (x - x0)^2 takes the cap's tip, centre + radius, back to x = 0
  explicit Squash(double centre) {
    const double tip = centre + kRadius;
    a = tip > 0 ? tip / ((tip - kX0) * (tip - kX0)) : 0.0;
  }
  double map(double x) const { return x > kX0 ? x - a * (x - kX0) * (x - kX0) : x; }
};

// The surfels after pressing the blobs together (4 frames) and holding them (3 frames).
Surfels press(const MultiSurfaceSettings& settings, std::size_t* rest_surfels) {
  const Scene scene = test::scene_from(
      test::sphere_object(kRadius, "[-0.12, 0.0, 0.0]", kSpacing) +
      test::sphere_object(kRadius, "[0.12, 0.0, 0.0]", kSpacing, "[0.2, 0.4, 0.8]"));
  Simulator sim(scene.sim);
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels, {1, 1}, settings);
  const auto place = [&](double c) {
    const Squash sq(-c);
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double sx = p.body[i] == 0 ? 1.0 : -1.0;
      const Vec3 r = p.rest[i] - Vec3(-sx * kStart, 0, 0);  // from the blob's rest centre
      const double x = sq.map(sx * r.x() - c);
      p.position[i] = Vec3(sx * x, r.y(), r.z());
    }
    surface.update(sim.phyxels(), sim.deformation_gradients());
  };
  for (int k = 1; k <= 4; ++k) place(kStart + (kPressed - kStart) * k / 4.0);  // press
  for (int k = 0; k < 3; ++k) place(kPressed);                                 // hold
  *rest_surfels = scene.surfels.size();
  return surface.surfels();
}

// Each surfel against the displaced surface of a body (the displacement field alone: the
// surfels of SurfelDeformer's map): signed distance from the tangent plane of the nearest
// displaced surfel of that body, and the angle between their normals.
struct Offset {
  bool near = false;
  double distance = 0, degrees = 0;
};
Offset offset(const Surfels& ref, const PointHash& hash, const Vec3& x, const Vec3& n, int body) {
  Offset o;
  double best = INFINITY;
  std::size_t k = 0;
  hash.for_each_within(x, 2 * kSpacing, [&](std::uint32_t j, double d2) {
    if (ref.body[j] == body && d2 < best) best = d2, k = j;
  });
  if (best == INFINITY) return o;
  const Vec3 nr = surfel_normal(ref, k);
  o.near = true;
  o.distance = (x - ref.center[k]).dot(nr);
  o.degrees = std::acos(std::clamp(n.dot(nr), -1.0, 1.0)) * 180 / 3.14159265358979;
  return o;
}

struct ContactResult {
  double max_off = 0;           // largest |distance| from the own blob's displaced surface, m
  double max_normal_deg = 0;    // largest angle from its normal
  double max_inside_other = 0;  // deepest behind the other blob's displaced surface, m
  double ref_inside_other = 0;  // the same of the displaced surfels themselves
  std::size_t surfels = 0, rest_surfels = 0;
};

ContactResult measure(const MultiSurfaceSettings& settings) {
  MultiSurfaceSettings off;  // the displacement field alone, as the merge control
  off.inside_fraction = 1e9, off.other_depth = 0;
  off.change_low = 10, off.change_high = 11, off.distance_low = 10, off.distance_high = 11;
  ContactResult r;
  const Surfels ref = press(off, &r.rest_surfels);
  const Surfels s = press(settings, &r.rest_surfels);
  const PointHash hash(ref.center, 2 * kSpacing);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int body = s.body[i];
    const Vec3 n = surfel_normal(s, i);
    const Offset own = offset(ref, hash, s.center[i], n, body);
    if (own.near) {
      r.max_off = std::max(r.max_off, std::abs(own.distance));
      r.max_normal_deg = std::max(r.max_normal_deg, own.degrees);
    }
    const Offset other = offset(ref, hash, s.center[i], -n, 1 - body);
    // Behind the other blob's surface, where that faces this one (its contact face).
    if (other.near && other.degrees < 60)
      r.max_inside_other = std::max(r.max_inside_other, -other.distance);
  }
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Offset other = offset(ref, hash, ref.center[i], -surfel_normal(ref, i), 1 - ref.body[i]);
    if (other.near && other.degrees < 60)
      r.ref_inside_other = std::max(r.ref_inside_other, -other.distance);
  }
  r.surfels = s.size();
  return r;
}

// Each blob keeps its own flattened surface: every surfel within 1 mm of its displaced surface
// and its normal within 20 degrees (measured 0 and 0; with one implicit surface over both
// blobs, 16.5 mm and 70 degrees: the bridge across the contact), no surfel deeper behind the
// other blob's contact face than the displaced surfaces themselves reach (first-order
// extrapolation of the squash: 8.9 mm) plus 1 mm, and about as many surfels as at rest.
TEST(SurfaceContact, PressedSolidBlobsKeepTheirOwnSurfaces) {
  const ContactResult r = measure({});
  std::printf(
      "contact: off %.4f m, normal %.1f deg, inside other %.4f m (displaced %.4f), surfels %zu / "
      "%zu\n",
      r.max_off, r.max_normal_deg, r.max_inside_other, r.ref_inside_other, r.surfels,
      r.rest_surfels);
  EXPECT_LT(r.max_off, 0.001);
  EXPECT_LT(r.max_normal_deg, 20.0);
  EXPECT_LT(r.max_inside_other, r.ref_inside_other + 0.001);
  EXPECT_GT(r.surfels, 0.95 * r.rest_surfels);
  EXPECT_LT(r.surfels, 1.1 * r.rest_surfels);
}

}  // namespace
}  // namespace pba
