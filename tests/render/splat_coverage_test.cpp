// A single head-on elliptical splat covers π·a·b pixels: the image plane is parallel to the
// splat, so its projection is the ellipse scaled by f/D exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

TEST(SplatCoverage, HeadOnEllipseCoversPiAB) {
  RenderSettings settings = test::bare_settings(160, 120);
  SplatRenderer renderer(settings);

  Camera camera;
  camera.position = {0, 0, 10};
  camera.target = {0, 0, 0};
  const double f = 0.5 * settings.height / std::tan(0.5 * glm::radians(camera.fov_y_degrees));
  const double px_per_unit = f / 10.0;
  const double a = 30.5, b = 14.25;  // semi-axes in pixels

  SplatFrame frame;
  frame.centers = {{0, 0, 0}};
  frame.axis_u = {{static_cast<float>(a / px_per_unit), 0, 0}};
  frame.axis_v = {{0, static_cast<float>(b / px_per_unit), 0}};
  frame.colors = {{0.2f, 0.3f, 0.4f}};
  const Image image = renderer.render(frame, camera);

  int covered = 0, inside_missing = 0, outside_covered = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool hit = !test::is_white(image, x, y);
      covered += hit;
      // Pixel centre relative to the image centre (the splat's projection), y up.
      const double dx = x + 0.5 - 0.5 * image.width, dy = 0.5 * image.height - (y + 0.5);
      const double inner = std::hypot(dx / (a - 1), dy / (b - 1));
      const double outer = std::hypot(dx / (a + 1), dy / (b + 1));
      inside_missing += inner < 1 && !hit;
      outside_covered += outer > 1 && hit;
    }
  }
  const double area = M_PI * a * b;
  const double perimeter = M_PI * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));
  EXPECT_NEAR(covered, area, 0.5 * perimeter);
  EXPECT_EQ(inside_missing, 0);
  EXPECT_EQ(outside_covered, 0);
}

// A splat far smaller than a pixel still covers about the prefilter disc (no aliasing to
// nothing), and not a huge area.
TEST(SplatCoverage, MinifiedSplatCoversAboutOnePixelDisc) {
  RenderSettings settings = test::bare_settings(64, 64);
  SplatRenderer renderer(settings);
  Camera camera;
  camera.position = {0, 0, 10};
  SplatFrame frame;
  test::add_splat(frame, {0.013f, 0.007f, 0}, {0, 0, 1}, 1e-4f, {0, 0, 0});
  const Image image = renderer.render(frame, camera);
  int covered = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) covered += !test::is_white(image, x, y);
  EXPECT_GE(covered, 1);
  EXPECT_LE(covered, 6);
}

}  // namespace
}  // namespace pba
