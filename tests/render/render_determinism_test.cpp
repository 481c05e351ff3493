// The same frame renders to identical bytes, in one renderer and in a fresh one, whatever the
// renderer drew before it (it clears only what the last frame wrote).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

TEST(RenderDeterminism, SameFrameSameBytes) {
  RenderSettings settings;
  settings.width = 128;
  settings.height = 96;
  SplatFrame frame = test::fibonacci_sphere(2000, {0, 1, 0}, 0.8f, {0.8f, 0.3f, 0.2f});
  frame.sphere_centers = {{1.2f, 0.3f, 0.5f}, {-1.1f, 0.4f, 0.2f}};
  frame.sphere_radii = {0.3f, 0.25f};
  frame.sphere_colors = {{0.2f, 0.6f, 0.9f}, {0.9f, 0.9f, 0.2f}};
  Camera camera;
  camera.position = {2, 2.5f, 5};
  camera.target = {0, 0.7f, 0};

  SplatRenderer a(settings);
  const Image first = a.render(frame, camera);
  const Image second = a.render(frame, camera);
  SplatRenderer b(settings);
  const Image third = b.render(frame, camera);
  EXPECT_EQ(first.rgba, second.rgba);
  EXPECT_EQ(first.rgba, third.rgba);

  // And it is not trivially constant.
  int non_background = 0;
  for (int y = 0; y < first.height; ++y)
    for (int x = 0; x < first.width; ++x) non_background += !test::is_white(first, x, y);
  EXPECT_GT(non_background, first.width * first.height / 10);
}

// A sequence of frames that write different parts of the targets and the shadow map: each
// gives the same bytes as in a fresh renderer. A frame that does not clear all that the frame
// before it wrote shows the old splats' depth, sums or shadow.
TEST(RenderDeterminism, EachFrameAsInAFreshRenderer) {
  SplatFrame big = test::fibonacci_sphere(3000, {0, 0.8f, 0}, 0.8f, {0.8f, 0.3f, 0.2f});
  SplatFrame left = test::fibonacci_sphere(800, {-0.9f, 0.3f, 0.4f}, 0.25f, {0.2f, 0.6f, 0.9f});
  SplatFrame right = test::fibonacci_sphere(800, {1.0f, 0.5f, -0.2f}, 0.3f, {0.9f, 0.9f, 0.2f});
  SplatFrame with_spheres = right;
  with_spheres.sphere_centers = {{-1.2f, 0.3f, 0.5f}};
  with_spheres.sphere_radii = {0.3f};
  with_spheres.sphere_colors = {{0.2f, 0.6f, 0.9f}};
  const SplatFrame empty;
  const std::vector<const SplatFrame*> sequence = {&big,          &left, &right, &big, &right,
                                                   &with_spheres, &left, &empty, &left};
  Camera camera;
  camera.position = {0.3f, 1.6f, 3.2f};
  camera.target = {0, 0.6f, 0};

  for (int variant = 0; variant < 3; ++variant) {
    RenderSettings settings;
    settings.width = 160;
    settings.height = 120;
    settings.shadow_map_size = 256;
    settings.shadows = variant != 1;
    settings.samples = variant == 2 ? 4 : 1;
    SCOPED_TRACE("variant " + std::to_string(variant));
    SplatRenderer renderer(settings);
    for (size_t k = 0; k < sequence.size(); ++k) {
      SCOPED_TRACE("frame " + std::to_string(k));
      const Image in_sequence = renderer.render(*sequence[k], camera);
      SplatRenderer fresh(settings);
      EXPECT_EQ(in_sequence.rgba, fresh.render(*sequence[k], camera).rgba);
    }
  }
}

}  // namespace
}  // namespace pba
