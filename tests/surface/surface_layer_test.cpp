// Where the implicit surface takes over part of an object (two blobs pressed together, the
// edge of a molten region), the surface must stay a single layer of splats: a displaced surfel
// left a little behind an implicit one, facing the same way, lies in its shadow and shows as a
// dark speck wherever the splats in front leave it visible (the speckled seam of blobs_merge,
// the dark dimple on the wax bunny's tail).
#include <gtest/gtest.h>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

constexpr double kRadius = 0.08, kSpacing = 0.02;

// Surfels that lie more than `depth` spacings behind the plane of a neighbour within `reach`
// spacings that faces the same way (normals within 60 degrees).
std::size_t doubled_surfels(const Surfels& s, double spacing, double reach, double depth) {
  const PointHash hash(s.center, reach * spacing);
  std::size_t count = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3 ni = surfel_normal(s, i);
    bool behind = false;
    hash.for_each_within(s.center[i], reach * spacing, [&](std::uint32_t j, double) {
      const Vec3 nj = surfel_normal(s, j);
      behind =
          behind || (ni.dot(nj) > 0.5 && (s.center[i] - s.center[j]).dot(nj) < -depth * spacing);
    });
    count += behind;
  }
  return count;
}

TEST(SurfaceLayer, PressedBlobsKeepASingleLayerOfSplats) {
  Scene scene = test::scene_from(
      test::sphere_object(kRadius, "[-0.12, 0.0, 0.0]", kSpacing) +
      test::sphere_object(kRadius, "[0.12, 0.0, 0.0]", kSpacing, "[0.2, 0.4, 0.8]"));
  Simulator sim(scene.sim);
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels,
                       std::vector<std::uint8_t>{1, 1});
  const std::size_t before = doubled_surfels(surface.surfels(), surface.spacing(0), 1.5, 0.5);
  // Pressed together by hand, then held: the contact faces flatten against each other.
  for (int k = 1; k <= 8; ++k) {
    const double c = 0.12 - 0.05 * std::min(k, 5) / 5.0;
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i)
      p.position[i] = p.rest[i] + Vec3(p.body[i] == 0 ? 0.12 - c : c - 0.12, 0, 0);
    surface.update(sim.phyxels(), sim.deformation_gradients());
  }
  const std::size_t after = doubled_surfels(surface.surfels(), surface.spacing(0), 1.5, 0.5);
  EXPECT_EQ(before, 0u);
  EXPECT_LE(after, surface.surfels().size() / 200)
      << after << " of " << surface.surfels().size() << " surfels lie behind another";
}

}  // namespace
}  // namespace pba
