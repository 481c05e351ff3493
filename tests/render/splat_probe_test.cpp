// render/splat_probe.h, the CPU copy of the splat passes' footprint and depth tests, against
// the renderer itself and on hand-made cases.
#include "render/splat_probe.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/splat_renderer.h"
#include "render/view_setup.h"
#include "render_test_util.h"

namespace pba {
namespace {

RenderSettings plain_settings() {
  RenderSettings s = test::bare_settings(160, 120);
  s.edge_antialiasing = false;  // hard edges: a pixel is drawn or not
  return s;
}

Camera front_camera() {
  Camera camera;
  camera.position = {0, 0, 10};
  camera.target = {0, 0, 0};
  return camera;
}

// The pixels the probe finds covered are the ones the renderer draws, for a tilted ellipse.
TEST(SplatProbe, CoveredPixelsAreTheRenderedOnes) {
  const RenderSettings settings = plain_settings();
  SplatFrame frame;
  frame.centers = {{0.3f, -0.4f, 0}};
  frame.axis_u = {glm::vec3(0.9f, 0.0f, 0.3f)};
  frame.axis_v = {glm::vec3(0.0f, 0.35f, 0.1f)};
  frame.colors = {{0.2f, 0.3f, 0.4f}};
  SplatRenderer renderer(settings);
  const Image image = renderer.render(frame, front_camera());
  const View view =
      camera_view(front_camera(), frame_bounds(frame), settings.width, settings.height);
  int covered = 0, differ = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::vector<ProbedSplat> p = probe_pixel(frame, view, x, y);
      const bool probed = !p.empty() && p[0].role == ProbedSplat::Role::Blended;
      covered += probed;
      differ += probed == test::is_white(image, x, y);
    }
  EXPECT_GT(covered, 200);
  EXPECT_LE(differ, 2);  // float rounding at the rim
}

// At the image centre: the front splat and one within its push-back blend, one far behind is
// hidden, and a clip line through the centre's left marks the splat it cuts.
TEST(SplatProbe, RolesAtOnePixel) {
  const RenderSettings settings = plain_settings();
  SplatFrame frame;
  const glm::vec3 n(0, 0, 1), color(0.5f);
  test::add_splat(frame, {0, 0, 0}, n, 1.0f, color);      // front
  test::add_splat(frame, {0, 0, -0.5f}, n, 1.0f, color);  // within one radius: blended
  test::add_splat(frame, {0, 0, -3.0f}, n, 1.0f, color);  // hidden
  test::add_splat(frame, {0.5f, 0, 0.1f}, n, 1.0f, color);
  frame.clips.assign(4, SplatClip{});
  frame.clips[3].a = {-1, 0, 0.2f};  // keeps -s <= 0.2: the centre pixel (s = -0.5) is cut
  const View view =
      camera_view(front_camera(), frame_bounds(frame), settings.width, settings.height);
  const std::vector<ProbedSplat> p =
      probe_pixel(frame, view, settings.width / 2, settings.height / 2);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].role, ProbedSplat::Role::Blended);
  EXPECT_EQ(p[1].role, ProbedSplat::Role::Blended);
  EXPECT_EQ(p[2].role, ProbedSplat::Role::Hidden);
  EXPECT_EQ(p[3].role, ProbedSplat::Role::Clipped);
  EXPECT_TRUE(p[3].has_clip_lines);
  EXPECT_NEAR(p[0].view_cosine, 1.0f, 1e-3f);
  EXPECT_NEAR(p[0].eye_depth, -10.0f, 1e-3f);
  EXPECT_NEAR(p[0].weight, 1.0f, 0.01f);
  EXPECT_FLOAT_EQ(p[0].reach, 1.5f);  // far inside
}

}  // namespace
}  // namespace pba
