// Hidden-surface removal: a splat behind another (beyond ε) contributes nothing, and a
// splat whose normal faces away from the eye is culled.
#include <gtest/gtest.h>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

RenderSettings small_settings() {
  return test::bare_settings(96, 96);
}

// Pixels where red clearly dominates blue, and where blue does.
void count_red_blue(const Image& im, int& red, int& blue) {
  red = blue = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const auto* p = im.pixel(x, y);
      red += p[0] > p[2] + 20;
      blue += p[2] > p[0] + 20;
    }
}

TEST(SplatVisibility, SplatBehindAnotherIsHidden) {
  SplatRenderer renderer(small_settings());
  Camera camera;
  camera.position = {0, 0, 5};
  SplatFrame frame;
  test::add_splat(frame, {0, 0, -1.5f}, {0, 0, 1}, 0.5f, {1, 0, 0});  // drawn first
  test::add_splat(frame, {0, 0, 0}, {0, 0, 1}, 0.5f, {0, 0, 1});
  int red = 0, blue = 0;
  count_red_blue(renderer.render(frame, camera), red, blue);
  EXPECT_EQ(red, 0);
  EXPECT_GT(blue, 500);

  // Swapped order gives the same answer.
  std::swap(frame.centers[0], frame.centers[1]);
  std::swap(frame.colors[0], frame.colors[1]);
  count_red_blue(renderer.render(frame, camera), red, blue);
  EXPECT_EQ(red, 0);
  EXPECT_GT(blue, 500);
}

TEST(SplatVisibility, BackFacingSplatIsCulled) {
  SplatRenderer renderer(small_settings());
  Camera camera;
  camera.position = {0, 0, 5};
  SplatFrame frame;
  test::add_splat(frame, {0, 0, 0}, {0, 0, 1}, 0.5f, {0, 0, 1});
  test::add_splat(frame, {0, 0, 1}, {0, 0, -1}, 0.5f, {1, 0, 0});  // in front, facing away
  int red = 0, blue = 0;
  count_red_blue(renderer.render(frame, camera), red, blue);
  EXPECT_EQ(red, 0);
  EXPECT_GT(blue, 500);

  // Turned towards the eye, it hides the blue one.
  frame.axis_v[1] = -frame.axis_v[1];
  count_red_blue(renderer.render(frame, camera), red, blue);
  EXPECT_GT(red, 500);
  EXPECT_EQ(blue, 0);
}

}  // namespace
}  // namespace pba
