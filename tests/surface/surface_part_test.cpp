// Two blobs brought into contact (their implicit surfaces merge over the faces that touch) and
// moved back to where they started: once the contact is over, the surface must return to the
// rest surface of each blob. A step between the region the implicit surface took over and the
// displaced surface around it casts a shadow band under grazing light (blobs_merge.toml).
#include <gtest/gtest.h>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

constexpr double kRadius = 0.08, kSpacing = 0.02, kStart = 0.12, kTouch = 0.085;

struct PartResult {
  double max_step = 0;        // largest |distance from the blob's centre - rest radius|, m
  double max_normal_deg = 0;  // largest angle between a surfel normal and the radial direction
  std::size_t surfels = 0, rest_surfels = 0;
  double rest_step = 0;  // the same measure over the rest surfels (sampling accuracy)
};

PartResult touch_and_part(int settle_frames) {
  const Scene scene = test::scene_from(
      test::sphere_object(kRadius, "[-0.12, 0.0, 0.0]", kSpacing) +
      test::sphere_object(kRadius, "[0.12, 0.0, 0.0]", kSpacing, "[0.2, 0.4, 0.8]"));
  Simulator sim(scene.sim);
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels, {1, 1});
  const auto place = [&](double c) {
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i)
      p.position[i] = p.rest[i] + Vec3(p.body[i] == 0 ? kStart - c : c - kStart, 0, 0);
    surface.update(sim.phyxels(), sim.deformation_gradients());
  };
  for (int k = 1; k <= 3; ++k) place(kStart + (kTouch - kStart) * k / 3.0);  // approach
  for (int k = 0; k < 3; ++k) place(kTouch);                                 // contact
  for (int k = 1; k <= 3; ++k) place(kTouch + (kStart - kTouch) * k / 3.0);  // part
  for (int k = 0; k < settle_frames; ++k) place(kStart);
  PartResult r;
  const auto measure = [](const Surfels& s, double* step, double* deg) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Vec3 c(s.body[i] == 0 ? -kStart : kStart, 0, 0);
      const Vec3 d = s.center[i] - c;
      *step = std::max(*step, std::abs(d.norm() - kRadius));
      if (deg) {
        const double cosine = std::clamp(surfel_normal(s, i).dot(d.normalized()), -1.0, 1.0);
        *deg = std::max(*deg, std::acos(cosine) * 180 / 3.14159265358979);
      }
    }
  };
  measure(surface.surfels(), &r.max_step, &r.max_normal_deg);
  measure(scene.surfels, &r.rest_step, nullptr);
  r.surfels = surface.surfels().size();
  r.rest_surfels = scene.surfels.size();
  return r;
}

// After the contact and 14 frames at rest (the implicit period of 10 frames is over), every
// surfel lies on its blob's rest sphere within a tenth of the phyxel spacing and faces out.
TEST(SurfacePart, SurfaceReturnsToTheRestSurfaceAfterContact) {
  const PartResult r = touch_and_part(14);
  EXPECT_LT(r.rest_step, 0.001);
  EXPECT_LT(r.max_step, 0.1 * kSpacing) << "rest sampling: " << r.rest_step;
  EXPECT_LT(r.max_normal_deg, 20.0);
  // Covered and not crowded: about as many surfels as at rest.
  EXPECT_GT(r.surfels, 0.9 * r.rest_surfels);
  EXPECT_LT(r.surfels, 1.2 * r.rest_surfels);
}

}  // namespace
}  // namespace pba
