// Clipped splats (render/splat_frame.h SplatClip): a splat ends at its clip lines, in the quad
// and the point path alike, in the visibility and attribute passes; (0, 0, 0) clips nothing.
#include <gtest/gtest.h>

#include <algorithm>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

struct Covered {
  int left = 0, right = 0, top = 0, bottom = 0;  // non-white pixels per half of the image
};

RenderSettings clip_settings() {
  RenderSettings settings;
  settings.width = 120;
  settings.height = 120;
  settings.ground = false;
  settings.shadows = true;
  // Hard edges: the counts are of the pixels a splat covers. (A lone face-on disc's rim is no
  // outline the edge anti-aliasing's tiles know, shading_regions.h, while a clipped one is.)
  settings.edge_antialiasing = false;
  return settings;
}

Camera clip_camera() {
  Camera camera;
  camera.position = {0, 0, 4};
  return camera;
}

// One splat of radius r at the origin, normal +z (u = r·x, v = r·y), seen head-on from z = 4,
// with the given clip lines.
SplatFrame clip_frame(float r, const SplatClip& clip, bool with_clips) {
  SplatFrame frame;
  test::add_splat(frame, {0, 0, 0}, {0, 0, 1}, r, {0.6f, 0.4f, 0.2f});
  // Two small far splats keep the framing (the camera fits the bounds of all).
  test::add_splat(frame, {-1, -1, -0.5f}, {0, 0, 1}, 0.01f, {0.6f, 0.4f, 0.2f});
  test::add_splat(frame, {1, 1, -0.5f}, {0, 0, 1}, 0.01f, {0.6f, 0.4f, 0.2f});
  EXPECT_NEAR(frame.axis_u[0].x, r, 1e-6f);
  EXPECT_NEAR(frame.axis_v[0].y, r, 1e-6f);
  if (with_clips) frame.clips = {clip, SplatClip{}, SplatClip{}};
  return frame;
}

Image render_clipped(float r, const SplatClip& clip, bool with_clips = true) {
  SplatRenderer renderer(clip_settings());
  return renderer.render(clip_frame(r, clip, with_clips), clip_camera());
}

bool covered(const Image& image, int x, int y, glm::vec2 centre) {
  const float dx = x + 0.5f - centre.x, dy = y + 0.5f - centre.y;
  return !test::is_white(image, x, y) && dx * dx + dy * dy < 40 * 40;
}

// The centre of the unclipped splat's pixels (a disc: its centre on screen).
glm::vec2 centroid(const Image& image) {
  glm::vec2 sum(0.0f);
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (covered(image, x, y, {60, 60})) sum += glm::vec2(x + 0.5f, y + 0.5f), ++n;
  return sum / static_cast<float>(std::max(n, 1));
}

// Covered pixels per half, 2 pixels either side of the centre left out (prefilter, rounding).
Covered count(const Image& image, glm::vec2 centre) {
  Covered c;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (!covered(image, x, y, centre)) continue;
      const float dx = x + 0.5f - centre.x, dy = y + 0.5f - centre.y;
      c.left += dx<-2, c.right += dx> 2;
      c.top += dy<-2, c.bottom += dy> 2;  // image rows run down: top is +y
    }
  return c;
}

void expect_clips(float r) {
  const Image unclipped = render_clipped(r, {});
  const glm::vec2 centre = centroid(unclipped);
  const Covered whole = count(unclipped, centre);
  EXPECT_GT(whole.left, 50);
  EXPECT_NEAR(whole.left, whole.right, 0.1 * whole.left);
  const Covered none = count(render_clipped(r, {}, false), centre);
  EXPECT_EQ(none.left, whole.left);
  EXPECT_EQ(none.right, whole.right);
  // s <= 0: the half x <= 0 stays.
  const Covered half = count(render_clipped(r, {{1, 0, 0}, {0, 0, 0}}), centre);
  EXPECT_EQ(half.right, 0);
  EXPECT_EQ(half.left, whole.left);
  // s <= 0 and t <= 0: the quarter x <= 0, y <= 0 (the image's lower left).
  const Covered quarter = count(render_clipped(r, {{1, 0, 0}, {0, 1, 0}}), centre);
  EXPECT_EQ(quarter.right, 0);
  EXPECT_EQ(quarter.top, 0);
  EXPECT_NEAR(quarter.bottom, whole.bottom / 2, 0.1 * whole.bottom);
  // An offset line: -s <= 0.5 removes the part x < -r/2.
  const Covered offset = count(render_clipped(r, {{-1, 0, 0.5f}, {0, 0, 0}}), centre);
  EXPECT_EQ(offset.right, whole.right);
  EXPECT_LT(offset.left, whole.left * 0.6);
  EXPECT_GT(offset.left, whole.left * 0.3);
}

TEST(SplatClip, QuadEndsAtItsClipLines) {
  expect_clips(0.4f);  // about 30 px on screen: a quad
}
TEST(SplatClip, PointEndsAtItsClipLines) {
  expect_clips(0.25f);  // about 19 px: a point
}

// The renderer compiles its splat programs for frames with clip lines when the first such frame
// comes: one renderer switching between both kinds gives each frame a fresh renderer's bytes.
TEST(SplatClip, OneRendererSwitchesBetweenFramesWithAndWithoutClipLines) {
  SplatRenderer renderer(clip_settings());
  for (float r : {0.4f, 0.25f}) {  // a quad and a point
    const SplatClip half{{1, 0, 0}, {0, 0, 0}};
    for (bool with_clips : {false, true, false, true}) {
      const Image image = renderer.render(clip_frame(r, half, with_clips), clip_camera());
      EXPECT_EQ(image.rgba, render_clipped(r, half, with_clips).rgba)
          << "r " << r << ", clip lines " << with_clips;
    }
  }
}

}  // namespace
}  // namespace pba
