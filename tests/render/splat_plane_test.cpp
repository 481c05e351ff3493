// A plane of overlapping splats of one colour, lit head-on without specular, renders the
// analytic Lambert value c·(ambient + intensity) everywhere: no holes, no normalization
// error, no shadow acne.
#include <gtest/gtest.h>

#include <cmath>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

void expect_lambert_plane(bool shadows, int lights = 1) {
  RenderSettings settings;
  settings.width = 160;
  settings.height = 120;
  settings.ground = false;
  settings.shadows = shadows;
  settings.ambient = 0.2f;
  settings.specular = 0;
  if (lights == 1)
    settings.lights = {DirectionalLight{{0, 0, -1}, {1, 1, 1}, 0.7f}};
  else  // same total: a head-on 0.4 plus a second head-on light of 0.3 in two colours
    settings.lights = {DirectionalLight{{0, 0, -1}, {1, 1, 1}, 0.4f},
                       DirectionalLight{{0, 0, -1}, {0.5f, 0.5f, 0.5f}, 0.3f},
                       DirectionalLight{{0, 0, -1}, {0.5f, 0.5f, 0.5f}, 0.3f},
                       DirectionalLight{{0, 0, 1}, {1, 1, 1}, 5.0f}};  // from behind: no effect
  SplatRenderer renderer(settings);

  // Jittered grid (irregular overlaps), larger than the view.
  const glm::vec3 color(0.6f, 0.4f, 0.2f);
  SplatFrame frame;
  const float h = 0.05f;
  for (int j = -50; j <= 50; ++j)
    for (int i = -60; i <= 60; ++i) {
      const float jx = 0.2f * h * std::sin(12.9898f * i + 78.233f * j);
      const float jy = 0.2f * h * std::cos(39.3468f * i + 11.135f * j);
      test::add_splat(frame, {i * h + jx, j * h + jy, 0}, {0, 0, 1}, 1.1f * h, color);
    }
  Camera camera;
  camera.position = {0, 0, 4};
  const Image image = renderer.render(frame, camera);

  int holes = 0, wrong = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const auto* p = image.pixel(x, y);
      holes += test::is_white(image, x, y);
      for (int c = 0; c < 3; ++c) wrong += std::abs(p[c] - test::srgb255(color[c] * 0.9)) > 2.0;
    }
  EXPECT_EQ(holes, 0);
  EXPECT_EQ(wrong, 0) << "centre pixel " << int(image.pixel(80, 60)[0]) << ","
                      << int(image.pixel(80, 60)[1]) << "," << int(image.pixel(80, 60)[2])
                      << " expected " << test::srgb255(color[0] * 0.9) << ","
                      << test::srgb255(color[1] * 0.9) << "," << test::srgb255(color[2] * 0.9);
}

TEST(SplatPlane, ConstantColourIsAnalyticLambert) {
  expect_lambert_plane(false);
}
TEST(SplatPlane, ConstantColourIsAnalyticLambertWithShadowMap) {
  expect_lambert_plane(true);
}
TEST(SplatPlane, LightsAddUp) {
  expect_lambert_plane(true, 4);
}

}  // namespace
}  // namespace pba
