// A sphere stretched by hand to 1.8 times its length (and 0.75 times its width): the
// displacement field alone pulls the surfels apart along the stretch; the multi surface
// splits and relaxes them so that the spacing stays within bounds everywhere:
//   - no two surfels closer than 0.45 s0 (s0: median nearest-neighbour distance at rest),
//   - no point of the stretched surface farther than 1.15 s0 from a surfel (the rest
//     sampling itself reaches 1.05 s0; the displacement field alone 1.4 s0).
#include <gtest/gtest.h>

#include <numbers>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

constexpr double kRadius = 0.1, kSpacing = 0.0125;
const Vec3 kStretch(1.8, 0.75, 0.75);

struct Spacing {
  double min_nearest = INFINITY, max_gap = 0;
};

Spacing measure(const Surfels& s) {
  Spacing m;
  const PointHash hash(s.center, 0.02);
  for (std::size_t i = 0; i < s.size(); ++i) {
    double best = INFINITY;
    hash.for_each_within(s.center[i], 0.05, [&](std::uint32_t j, double d2) {
      if (j != i) best = std::min(best, d2);
    });
    m.min_nearest = std::min(m.min_nearest, std::sqrt(best));
  }
  // Dense points on the stretched sphere (the exact surface), each to its nearest surfel.
  const int n = 20000;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double y = 1.0 - 2.0 * (k + 0.5) / n, ring = std::sqrt(1 - y * y), phi = golden * k;
    const Vec3 q =
        kRadius * Vec3(std::cos(phi) * ring, y, std::sin(phi) * ring).cwiseProduct(kStretch);
    double best = INFINITY;
    hash.for_each_within(q, 0.05, [&](std::uint32_t, double d2) { best = std::min(best, d2); });
    m.max_gap = std::max(m.max_gap, std::sqrt(best));
  }
  return m;
}

Spacing stretched(const MultiSurfaceSettings& settings, double* s0) {
  const Scene scene = test::scene_from(test::sphere_object(kRadius, "[0.0, 0.0, 0.0]", kSpacing));
  Simulator sim(scene.sim);
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels, {1}, settings);
  for (int k = 1; k <= 6; ++k) {
    const Vec3 a = Vec3::Ones() + (kStretch - Vec3::Ones()) * (k / 6.0);
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = p.rest[i].cwiseProduct(a);
    surface.update(sim.phyxels(), sim.deformation_gradients());
  }
  *s0 = surface.spacing(0);
  test::debug_png(settings.resample.fill_passes ? "stretch_multi" : "stretch_disp",
                  test::splats(surface.surfels()), {0.1f, 0.2f, 0.6f});
  return measure(surface.surfels());
}

TEST(SurfaceStretch, SpacingStaysWithinBounds) {
  double s0 = 0;
  const Spacing m = stretched({}, &s0);
  std::printf("s0 %.4f  min nearest %.3f s0  max gap %.3f s0\n", s0, m.min_nearest / s0,
              m.max_gap / s0);
  EXPECT_GE(m.min_nearest, 0.45 * s0);
  EXPECT_LE(m.max_gap, 1.15 * s0);
}

// The bound is tight enough to fail without resampling (the check can fail).
TEST(SurfaceStretch, DisplacementAloneBreaksTheBound) {
  MultiSurfaceSettings no_resampling;
  no_resampling.resample.fill_passes = 0;
  no_resampling.change_low = 10, no_resampling.change_high = 11;  // never blend
  double s0 = 0;
  const Spacing m = stretched(no_resampling, &s0);
  std::printf("displacement only: max gap %.3f s0\n", m.max_gap / s0);
  EXPECT_GT(m.max_gap, 1.15 * s0);
}

}  // namespace
}  // namespace pba
