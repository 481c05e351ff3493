// A Fibonacci-sampled sphere of splats (about 2× overlap) has no background pixel inside its
// analytic silhouette, shrunk by 2 px, from any of 6 directions; and nothing outside it.
#include <gtest/gtest.h>

#include <cmath>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

TEST(SplatSphere, NoHolesInsideSilhouetteFromSixSides) {
  RenderSettings settings;
  settings.width = 160;
  settings.height = 120;
  settings.ground = false;
  SplatRenderer renderer(settings);
  const SplatFrame frame = test::fibonacci_sphere(3000, {0, 0, 0}, 1.0f, {0.5f, 0.5f, 0.5f});

  const float distance = 4;
  const glm::vec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::vec3& d : dirs) {
    Camera camera;
    camera.position = d * distance;
    camera.up = std::abs(d.y) > 0.5f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const Image image = renderer.render(frame, camera);
    // The sphere is centred in view: its silhouette is a circle of angular radius asin(R/D).
    const double f = 0.5 * settings.height / std::tan(0.5 * glm::radians(camera.fov_y_degrees));
    const double r_px = f * std::tan(std::asin(1.0 / distance));
    int holes = 0, outside = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const double r = std::hypot(x + 0.5 - 0.5 * image.width, y + 0.5 - 0.5 * image.height);
        const bool bg = test::is_white(image, x, y);
        holes += r < r_px - 2 && bg;
        outside += r > r_px + 2 && !bg;
      }
    EXPECT_EQ(holes, 0) << "view from " << d.x << "," << d.y << "," << d.z;
    EXPECT_EQ(outside, 0) << "view from " << d.x << "," << d.y << "," << d.z;
  }
}

}  // namespace
}  // namespace pba
