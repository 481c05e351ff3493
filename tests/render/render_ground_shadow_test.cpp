// A horizontal disc of splats above the ground, lit from straight above, darkens the ground
// directly below it compared with ground nearby; without shadows it does not.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

SplatFrame disc_above_ground() {
  SplatFrame frame;
  const float h = 0.05f;
  for (int j = -10; j <= 10; ++j)
    for (int i = -10; i <= 10; ++i)
      if (i * i + j * j <= 100)
        test::add_splat(frame, {i * h, 1.0f, j * h}, {0, 1, 0}, 1.2f * h, {0.9f, 0.9f, 0.9f});
  return frame;
}

// Brightness (sum of channels) at the pixel where world point p projects.
int brightness_at(const Image& im, const Camera& cam, glm::vec3 p) {
  const glm::mat4 proj = glm::perspective(glm::radians(cam.fov_y_degrees),
                                          float(im.width) / float(im.height), 0.1f, 100.0f);
  const glm::vec4 clip = proj * glm::lookAt(cam.position, cam.target, cam.up) * glm::vec4(p, 1);
  const int x = static_cast<int>((clip.x / clip.w * 0.5f + 0.5f) * im.width);
  const int y = static_cast<int>((0.5f - clip.y / clip.w * 0.5f) * im.height);
  const auto* px = im.pixel(x, y);
  return px[0] + px[1] + px[2];
}

TEST(RenderGroundShadow, DiscShadowsTheGroundBelowIt) {
  RenderSettings settings;
  settings.width = 160;
  settings.height = 120;
  settings.lights = {DirectionalLight{{0, -1, 0}, {1, 1, 1}, 1.0f}};
  settings.ground_color = glm::vec3(0.5f);
  Camera camera;
  camera.position = {0, 0.5f, 4};  // below the disc: it is back-facing here, the ground shows
  camera.target = {0, 0.2f, 0};
  const SplatFrame frame = disc_above_ground();

  SplatRenderer with_shadows(settings);
  const Image lit = with_shadows.render(frame, camera);
  const int below = brightness_at(lit, camera, {0, 0, 0});
  const int beside = brightness_at(lit, camera, {0.9f, 0, 0});
  EXPECT_LT(below, 0.7 * beside) << below << " vs " << beside;

  settings.shadows = false;
  SplatRenderer without(settings);
  const Image flat = without.render(frame, camera);
  EXPECT_NEAR(brightness_at(flat, camera, {0, 0, 0}), brightness_at(flat, camera, {0.3f, 0, 0}), 6);
  // The ground is drawn at all (not background white).
  EXPECT_LT(brightness_at(flat, camera, {0, 0, 0}), 3 * 250);
}

// Shadows fall on splats too: the disc darkens a plane of splats (no ground) below it.
TEST(RenderGroundShadow, DiscShadowsSplatsBelowIt) {
  RenderSettings settings;
  settings.width = 160;
  settings.height = 120;
  settings.ground = false;
  settings.lights = {DirectionalLight{{0, -1, 0}, {1, 1, 1}, 1.0f}};
  SplatFrame frame = disc_above_ground();
  const float h = 0.05f;
  for (int j = -30; j <= 30; ++j)
    for (int i = -30; i <= 30; ++i)
      test::add_splat(frame, {i * h, 0, j * h}, {0, 1, 0}, 1.1f * h, {0.5f, 0.5f, 0.5f});
  Camera camera;
  camera.position = {0, 3, 4};  // the ray to the origin passes beside the disc
  camera.target = {0, 0, 0};
  SplatRenderer renderer(settings);
  const Image image = renderer.render(frame, camera);
  const int below = brightness_at(image, camera, {0, 0, 0});
  const int beside = brightness_at(image, camera, {1.0f, 0, 0});
  EXPECT_LT(below, 0.7 * beside) << below << " vs " << beside;
  EXPECT_LT(beside, 3 * 250);  // the plane is there, not background
}

}  // namespace
}  // namespace pba
