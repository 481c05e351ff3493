// Splats within ε of the front surface blend (BHZK05 passes 1–2): where a red and a blue
// splat overlap, the normalized colour is a mix of both, with weights falling off from each
// centre. The blue one lies slightly behind (0.1 radii): without the ε offset of the
// visibility pass it would be hidden there.
#include <gtest/gtest.h>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

TEST(SplatBlending, OverlappingSplatsWithinEpsilonBlend) {
  RenderSettings settings = test::bare_settings(128, 64);
  settings.specular = 0;
  settings.lights = {DirectionalLight{{0, 0, -1}, {1, 1, 1}, 0.8f}};
  SplatRenderer renderer(settings);
  Camera camera;
  camera.position = {0, 0, 4};
  SplatFrame frame;
  test::add_splat(frame, {-0.3f, 0, 0}, {0, 0, 1}, 0.5f, {1, 0, 0});
  test::add_splat(frame, {0.3f, 0, -0.05f}, {0, 0, 1}, 0.5f, {0, 0, 1});
  const Image image = renderer.render(frame, camera);

  // 22 px per unit: the overlap is x ∈ [-0.2, 0.2], pixels 60..68.
  const auto* mid = image.pixel(64, 32);  // about equidistant: similar weights
  EXPECT_GT(mid[0], 120);
  EXPECT_GT(mid[2], 120);
  // Left of the middle red dominates, right of it blue, still both present.
  const auto* left = image.pixel(61, 32);
  const auto* right = image.pixel(67, 32);
  EXPECT_GT(left[0], left[2] + 10);
  EXPECT_GT(left[2], 30);
  EXPECT_GT(right[2], right[0] + 10);
  EXPECT_GT(right[0], 30);
}

}  // namespace
}  // namespace pba
