// The same frame renders to identical bytes, in one renderer and in a fresh one.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pba
