// CPU back-face culling keeps exactly the splats whose cross(u, v) faces the viewer, in order.
#include <gtest/gtest.h>

#include "render/splat_culling.h"
#include "render_test_util.h"

namespace pba {
namespace {

TEST(SplatCulling, KeepsFrontFacingInOrder) {
  SplatFrame frame;
  test::add_splat(frame, {0, 0, 0}, {0, 0, 1}, 0.1f, {1, 0, 0});   // faces +z
  test::add_splat(frame, {0, 0, 1}, {0, 0, -1}, 0.1f, {0, 1, 0});  // faces -z
  test::add_splat(frame, {1, 0, 0}, {0, 0, 1}, 0.1f, {0, 0, 1});   // faces +z
  SplatArrays out;

  keep_front_facing_perspective(frame, {0, 0, 5}, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out.colors[0], glm::vec3(1, 0, 0));
  EXPECT_EQ(out.colors[1], glm::vec3(0, 0, 1));
  EXPECT_EQ(out.axis_u[1], frame.axis_u[2]);

  // The eye between the splats at z = 0 and z = 1 sees the -z one from its front side too.
  keep_front_facing_perspective(frame, {0, 0, 0.5f}, out);
  EXPECT_EQ(out.size(), 3u);

  keep_front_facing_orthographic(frame, {0, 0, 1}, out);  // looking along +z
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out.colors[0], glm::vec3(0, 1, 0));
}

}  // namespace
}  // namespace pba
