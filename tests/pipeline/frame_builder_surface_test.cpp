// The per-object surface choice in the frame builder: surface = "displacement" gives exactly
// the frames of before (the golden tests check the images), and "multi" replaces only the
// surfels of the objects that chose it.
#include <gtest/gtest.h>

#include "../surface/surface_test_util.h"
#include "pipeline/frame_builder.h"

namespace pba {
namespace {

const char* kTwoBlobs = R"(
[[object]]
shape = "sphere"
size = [0.08]
position = [-0.1, 0.0, 0.0]
phyxel_spacing = 0.02
surface = "displacement"
[[object]]
shape = "sphere"
size = [0.08]
position = [0.1, 0.0, 0.0]
phyxel_spacing = 0.02
surface = "multi"
)";

TEST(FrameBuilderSurface, DisplacementObjectsKeepTheirFramesExactly) {
  const Scene scene = test::scene_from(kTwoBlobs);
  ASSERT_EQ(scene.multi_surface, (std::vector<std::uint8_t>{0, 1}));
  Simulator sim(scene.sim);
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i)
    p.position[i] = p.rest[i] + Vec3(0.01 * std::sin(20 * p.rest[i].y()), 0, 0);
  const std::vector<Mat3> f = sim.deformation_gradients();
  RenderSpec render;
  FrameBuilder plain(sim, scene.surfels, scene.static_surfels, render, {{1, 0, 0}, {0, 1, 0}});
  FrameBuilder mixed(sim, scene.surfels, scene.static_surfels, render, {{1, 0, 0}, {0, 1, 0}},
                     scene.multi_surface);
  const SplatFrame a = plain.build(sim, f), b = mixed.build(sim, f);
  // Object 0's surfels come first in both, identical to the last bit.
  std::size_t first = 0;
  while (first < scene.surfels.size() && scene.surfels.body[first] == 0) ++first;
  ASSERT_GT(first, 100u);
  ASSERT_GE(b.centers.size(), first);
  for (std::size_t s = 0; s < first; ++s) {
    ASSERT_EQ(a.centers[s], b.centers[s]) << s;
    ASSERT_EQ(a.axis_u[s], b.axis_u[s]) << s;
    ASSERT_EQ(a.colors[s], b.colors[s]) << s;
  }
  // Object 1 is drawn by the multi surface: about as many surfels, all near its sphere.
  const std::size_t multi = b.centers.size() - first;
  EXPECT_NEAR(static_cast<double>(multi), static_cast<double>(scene.surfels.size() - first),
              0.3 * static_cast<double>(scene.surfels.size() - first));
  for (std::size_t s = first; s < b.centers.size(); ++s) EXPECT_GT(b.centers[s].x, 0.0f);
}

}  // namespace
}  // namespace pba
