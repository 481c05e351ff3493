// Surfel density over a long clip: a sphere wobbling smoothly (no topological change) for many
// output frames keeps its surfel count. The rest sampling has gaps up to about 1.05 s0, so a
// gap search around every surfel at every frame (accept at 1 s0) keeps adding surfels (here
// +0.9 % over 30 frames; 1-3 % per frame on the finer samplings of bench/surface_bench). The
// multi surface tests only the surfels that moved or stretched: the count must stay within
// 0.5 % of the rest count over 30 frames (measured +0.07 %).
#include <gtest/gtest.h>

#include <cmath>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

TEST(SurfaceDensity, CountStaysBoundedOverLongWobble) {
  const Scene scene = test::scene_from(test::sphere_object(0.1, "[0.0, 0.0, 0.0]", 0.0125));
  Simulator sim(scene.sim);
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels, {1});
  const std::size_t start = surface.surfels().size();
  std::size_t low = start, high = start;
  for (int k = 1; k <= 30; ++k) {
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.rest[i];
      p.position[i] =
          x + 0.008 * std::sin(0.7 * k) * Vec3(std::sin(20 * x.y()), 0, std::cos(20 * x.x()));
    }
    surface.update(sim.phyxels(), sim.deformation_gradients());
    low = std::min(low, surface.surfels().size());
    high = std::max(high, surface.surfels().size());
  }
  std::printf("surfels %zu at rest, %zu .. %zu over 30 frames\n", start, low, high);
  EXPECT_LE(static_cast<double>(high), 1.005 * static_cast<double>(start));
  EXPECT_GE(static_cast<double>(low), 0.995 * static_cast<double>(start));
}

}  // namespace
}  // namespace pba
