// CPU splat selection keeps exactly the splats whose cross(u, v) faces the viewer, in order,
// and draws as points only those small on screen and clear of the image border.
#include <gtest/gtest.h>

#include "render/splat_culling.h"
#include "render/view_setup.h"
#include "render_test_util.h"

namespace pba {
namespace {

size_t total(const SplatSelection& s) {
  return s.points.size() + s.quads.size();
}

View view_from(const glm::vec3& eye, const glm::vec3& target) {
  Camera camera;
  camera.position = eye;
  camera.target = target;
  Bounds bounds;
  bounds.center = target;
  bounds.radius = 2;
  bounds.empty = false;
  return camera_view(camera, bounds, 320, 240);
}

TEST(SplatCulling, KeepsFrontFacingInOrder) {
  SplatFrame frame;
  test::add_splat(frame, {0, 0, 0}, {0, 0, 1}, 0.01f, {1, 0, 0});     // faces +z
  test::add_splat(frame, {0, 0, 1}, {0, 0, -1}, 0.01f, {0, 1, 0});    // faces -z
  test::add_splat(frame, {0.1f, 0, 0}, {0, 0, 1}, 0.01f, {0, 0, 1});  // faces +z
  SplatSelection out;

  select_front_facing_perspective(frame, 0, 3, {0, 0, 5}, view_from({0, 0, 5}, {0, 0, 0}), 1.0f,
                                  out);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_EQ(out.quads.size(), 0u);
  EXPECT_EQ(out.points.colors[0], glm::vec3(1, 0, 0));
  EXPECT_EQ(out.points.colors[1], glm::vec3(0, 0, 1));
  EXPECT_EQ(out.points.axis_u[1], frame.axis_u[2]);

  // The eye between the splats at z = 0 and z = 1 sees the -z one from its front side too.
  select_front_facing_perspective(frame, 0, 3, {0, 0, 0.5f}, view_from({0, 0, 0.5f}, {0, 0, 0}),
                                  1.0f, out);
  EXPECT_EQ(total(out), 3u);

  const View ortho = light_view({0, 0, 1}, Bounds{{0, 0, 0.5f}, 2, false}, 256);
  select_front_facing_orthographic(frame, 0, 3, {0, 0, 1}, ortho, 1.0f, out);  // looking along +z
  ASSERT_EQ(total(out), 1u);
  ASSERT_EQ(out.points.size(), 1u);
  EXPECT_EQ(out.points.colors[0], glm::vec3(0, 1, 0));

  // A range: the splats 1 and 2 only, seen from +z.
  select_front_facing_perspective(frame, 1, 3, {0, 0, 5}, view_from({0, 0, 5}, {0, 0, 0}), 1.0f,
                                  out);
  ASSERT_EQ(total(out), 1u);
  EXPECT_EQ(out.points.colors[0], glm::vec3(0, 0, 1));
}

TEST(SplatCulling, LargeSplatsAndSplatsAtTheBorderAreQuads) {
  SplatFrame frame;
  test::add_splat(frame, {0, 0, 0}, {0, 0, 1}, 0.01f, {1, 0, 0});    // a few pixels: point
  test::add_splat(frame, {0, 0, 0}, {0, 0, 1}, 0.5f, {0, 1, 0});     // ~40 px: quad
  test::add_splat(frame, {0, 0, 4.5f}, {0, 0, 1}, 0.2f, {0, 0, 1});  // close to the eye: quad
  const View v = view_from({0, 0, 5}, {0, 0, 0});
  // The right image border at depth 5: x = tan(fov/2)·aspect·5.
  const float x_border = 5.0f / v.proj[0][0];
  test::add_splat(frame, {x_border - 0.01f, 0, 0}, {0, 0, 1}, 0.01f, {1, 1, 0});  // at the border
  test::add_splat(frame, {x_border + 0.01f, 0, 0}, {0, 0, 1}, 0.01f, {1, 0, 1});  // just outside
  SplatSelection out;
  select_front_facing_perspective(frame, 0, frame.centers.size(), {0, 0, 5}, v, 1.0f, out);
  ASSERT_EQ(out.points.size(), 1u);
  EXPECT_EQ(out.points.colors[0], glm::vec3(1, 0, 0));
  ASSERT_EQ(out.quads.size(), 4u);
  EXPECT_EQ(out.quads.colors[0], glm::vec3(0, 1, 0));
  EXPECT_EQ(out.quads.colors[1], glm::vec3(0, 0, 1));
  EXPECT_EQ(out.quads.colors[2], glm::vec3(1, 1, 0));
  EXPECT_EQ(out.quads.colors[3], glm::vec3(1, 0, 1));
}

}  // namespace
}  // namespace pba
