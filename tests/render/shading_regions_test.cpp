// The shading pass drawn in regions with cheaper shader variants (render/shading_regions.h)
// gives the same bytes as the full shader on every pixel, and the regions tile the screen.
#include "render/shading_regions.h"

#include <gtest/gtest.h>

#include <vector>

#include "render/splat_culling.h"
#include "render/splat_renderer.h"
#include "render_test_util.h"

namespace pba {
namespace {

struct Case {
  const char* name;
  bool shadows, ground;
  glm::vec3 eye, light;
  bool patch = false;    // a flat square facing the eye: its box bounds its image tightly
  bool edge_aa = false;  // with edge anti-aliasing (its blends reach one pixel past outlines)
  // Pixels per side: large ones put outlines and shadow edges at every offset within a
  // tile, so that a bound a few pixels too small shows.
  int width = 160, height = 120;
};

// A square of splats in the plane z = 0, facing +z, its lower edge above the ground. Its
// border is a sharp edge: the outer splats are clipped half-way out (s along x, t along y),
// so that the edge anti-aliasing's outline tiles (shading_regions.h) hold it though the
// splats face the eye.
SplatFrame square_patch() {
  SplatFrame f;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      test::add_splat(f, {-0.3f + 0.02f * i, 0.2f + 0.02f * j, 0}, {0, 0, 1}, 0.02f,
                      {0.8f, 0.6f, 0.4f});
      SplatClip clip;
      if (i == 0 || i == 29) clip.a = {i == 0 ? -1.0f : 1.0f, 0, 0.5f};
      if (j == 0 || j == 29) clip.b = {0, j == 0 ? -1.0f : 1.0f, 0.5f};
      f.clips.push_back(clip);
    }
  return f;
}

class ShadingRegionsBytes : public ::testing::TestWithParam<Case> {};

TEST_P(ShadingRegionsBytes, SameBytesAsTheFullShaderOnEveryPixel) {
  const Case& c = GetParam();
  RenderSettings settings;
  settings.width = c.width;
  settings.height = c.height;
  settings.shadows = c.shadows;
  settings.ground = c.ground;
  settings.shadow_map_size = 256;
  settings.edge_antialiasing = c.edge_aa;
  settings.lights = {DirectionalLight{c.light, glm::vec3(1), 1.2f},
                     DirectionalLight{{0.7f, -0.3f, -0.5f}, {0.75f, 0.82f, 1.0f}, 0.4f}};
  SplatFrame frame = c.patch
                         ? square_patch()
                         : test::fibonacci_sphere(1500, {0.1f, 0.5f, 0}, 0.4f, {0.8f, 0.6f, 0.4f});
  Camera camera;
  camera.position = c.eye;
  camera.target = {0, 0.4f, 0};

  SplatRenderer regions(settings);
  settings.shading_regions = false;
  SplatRenderer full(settings);
  const Image a = regions.render(frame, camera);
  const Image b = full.render(frame, camera);
  EXPECT_EQ(a.rgba, b.rgba);

  // Not trivially so: the object and (with shadows) its shadow show.
  int dark = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) dark += a.pixel(x, y)[2] < 150;
  EXPECT_GT(dark, 200);
}

INSTANTIATE_TEST_SUITE_P(
    Views, ShadingRegionsBytes,
    ::testing::Values(
        Case{"far_shadows", true, true, {0, 1.2f, 3.5f}, {-0.5f, -1, -0.45f}},
        Case{"far_no_shadows", false, true, {0, 1.2f, 3.5f}, {-0.5f, -1, -0.45f}},
        Case{"no_ground", true, false, {0.5f, 0.9f, 2.5f}, {-0.5f, -1, -0.45f}},
        Case{"low_light", true, true, {-1, 0.6f, 2.5f}, {-1, -0.15f, 0.2f}},
        Case{"close_eye", true, true, {0.2f, 0.7f, 0.75f}, {-0.5f, -1, -0.45f}},
        Case{"from_below", true, true, {0, -0.6f, 2.0f}, {-0.5f, -1, -0.45f}},
        Case{"patch", true, true, {0, 0.5f, 1.6f}, {-0.3f, -1, -0.5f}, true},
        Case{"edge_aa", true, true, {0.2f, 0.7f, 0.75f}, {-0.5f, -1, -0.45f}, false, true},
        Case{"patch_edge_aa", true, true, {0, 0.5f, 1.6f}, {-0.3f, -1, -0.5f}, true, true},
        Case{"sphere_at_the_border", false, true, {0.75f, 0.55f, 0.6f}, {-0.5f, -1, -0.45f}},
        Case{"sphere_at_the_border_edge_aa",
             false,
             true,
             {0.75f, 0.55f, 0.6f},
             {-0.5f, -1, -0.45f},
             false,
             true},
        Case{"large_far_shadows",
             true,
             true,
             {0, 1.2f, 3.5f},
             {-0.5f, -1, -0.45f},
             false,
             false,
             480,
             360},
        Case{"large_low_light",
             true,
             true,
             {-1, 0.6f, 2.5f},
             {-1, -0.15f, 0.2f},
             false,
             false,
             480,
             360},
        Case{"large_patch_edge_aa",
             true,
             true,
             {0, 0.5f, 1.6f},
             {-0.3f, -1, -0.5f},
             true,
             true,
             480,
             360}),
    [](const auto& view) { return std::string(view.param.name); });

// Every pixel of the screen is in exactly one rectangle.
void expect_tiling(const ShadingRegions& r, int w, int h) {
  std::vector<int> count(static_cast<size_t>(w) * h, 0);
  for (const auto* set : {&r.shadowed_outline, &r.lit_outline, &r.shadowed, &r.lit,
                          &r.ground_shadowed, &r.ground, &r.inner_ground, &r.background})
    for (const PixelRect& q : *set) {
      ASSERT_FALSE(q.empty());
      ASSERT_GE(q.x0, 0);
      ASSERT_GE(q.y0, 0);
      ASSERT_LE(q.x1, w);
      ASSERT_LE(q.y1, h);
      for (int y = q.y0; y < q.y1; ++y)
        for (int x = q.x0; x < q.x1; ++x) ++count[static_cast<size_t>(y) * w + x];
    }
  for (int k : count) ASSERT_EQ(k, 1);
}

long area(const std::vector<PixelRect>& rects) {
  long sum = 0;
  for (const PixelRect& q : rects) sum += q.area();
  return sum;
}

bool inside(const std::vector<PixelRect>& rects, const glm::vec2& px) {
  for (const PixelRect& q : rects)
    if (px.x >= q.x0 && px.y >= q.y0 && px.x <= q.x1 && px.y <= q.y1) return true;
  return false;
}

// A 320×240 view of `bounds` from `eye`, looking at (0, 0.4, 0).
View view_of(const Bounds& bounds, const glm::vec3& eye) {
  Camera camera;
  camera.position = eye;
  camera.target = {0, 0.4f, 0};
  return camera_view(camera, bounds, 320, 240);
}

TEST(ShadingRegions, TileTheScreenAndLeaveOutTheEmptySky) {
  SplatFrame frame = test::fibonacci_sphere(500, {0, 0.5f, 0}, 0.4f, {1, 1, 1});
  const Bounds bounds = frame_bounds(frame);
  const View cam = view_of(bounds, {0, 1.2f, 3.5f});
  GroundDisc ground{true, {0, 0, 0}, {0, 1, 0}, {0, 0, 0}, 4 * bounds.radius};
  const View light = light_view({-0.5f, -1, -0.45f}, bounds, 512);
  const float texel = 2 * bounds.radius / 512;
  const ShadingRegions r =
      shading_regions(cam, bounds, 1.0f, ground, {true, light, 1.5f * texel, texel});
  expect_tiling(r, 320, 240);
  ASSERT_FALSE(r.shadowed.empty());
  EXPECT_TRUE(r.lit.empty());  // with shadows the splats are in the shadowed rectangles
  EXPECT_FALSE(r.ground_shadowed.empty());  // the shadow reaches past the sphere's image
  EXPECT_FALSE(r.ground.empty());
  EXPECT_FALSE(r.background.empty());
  EXPECT_LT(area(r.shadowed) + area(r.ground_shadowed), 320 * 240 / 2);

  // Without shadows or ground: the splats' rectangle and the background.
  const ShadingRegions plain = shading_regions(cam, bounds, 1.0f, GroundDisc{}, {});
  expect_tiling(plain, 320, 240);
  EXPECT_TRUE(plain.shadowed.empty());
  EXPECT_FALSE(plain.lit.empty());
  EXPECT_TRUE(plain.ground_shadowed.empty());
  EXPECT_TRUE(plain.ground.empty());

  // An eye inside the splats' box cannot bound their image: the whole screen is shaded.
  Camera inside;
  inside.position = {0, 0.5f, 0.1f};
  inside.target = {0, 0.5f, -1};
  const ShadingRegions all =
      shading_regions(camera_view(inside, bounds, 320, 240), bounds, 1.0f, GroundDisc{}, {});
  expect_tiling(all, 320, 240);
  EXPECT_TRUE(all.background.empty());
}

// The splats the camera draws (the culling's DrawnSplats) bound the lit rectangles more tightly
// than the frame's box, and they still hold every drawn point's centre with its square.
TEST(ShadingRegions, DrawnSplatsBoundTheLitRectangleTighterThanTheBox) {
  SplatFrame frame = test::fibonacci_sphere(4000, {0, 0.5f, 0}, 0.4f, {1, 1, 1});
  const Bounds bounds = frame_bounds(frame);
  const glm::vec3 eye(0, 0.9f, 1.6f);
  const View cam = view_of(bounds, eye);
  SplatSelection sel;
  select_front_facing_perspective(frame, 0, frame.centers.size(), eye, cam, 1.0f, sel);
  ASSERT_GT(sel.points.size(), 1000u);
  const ShadingRegions box = shading_regions(cam, bounds, 1.0f, GroundDisc{}, {});
  const ShadingRegions tight = shading_regions(cam, bounds, 1.0f, GroundDisc{}, {}, &sel.drawn);
  expect_tiling(tight, 320, 240);
  EXPECT_LT(area(tight.lit), 0.8 * area(box.lit));
  for (const glm::vec3& c : sel.points.centers) {
    const glm::vec4 clip = cam.proj * cam.view * glm::vec4(c, 1.0f);
    const glm::vec2 px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * cam.viewport;
    for (const glm::vec2& corner :
         {px - 1.0f, px + 1.0f, glm::vec2(px.x - 1, px.y + 1), glm::vec2(px.x + 1, px.y - 1)})
      EXPECT_TRUE(inside(tight.lit, corner));
  }
}

// With edge anti-aliasing its variant takes only the tiles that may hold the outline (the
// culling's outline tiles): a ring round a sphere's image, not its inside.
TEST(ShadingRegions, EdgeAntialiasingTakesTheOutlineTilesOnly) {
  SplatFrame frame = test::fibonacci_sphere(20000, {0, 0.5f, 0}, 0.4f, {1, 1, 1});
  const Bounds bounds = frame_bounds(frame);
  const glm::vec3 eye(0, 0.7f, 1.4f);
  Camera camera;
  camera.position = eye;
  camera.target = {0, 0.4f, 0};
  const View cam = camera_view(camera, bounds, 640, 480);
  SplatSelection sel;
  select_front_facing_perspective(frame, 0, frame.centers.size(), eye, cam, 1.0f, sel);
  const ShadingRegions hard = shading_regions(cam, bounds, 1.0f, GroundDisc{}, {}, &sel.drawn);
  const ShadingRegions smooth =
      shading_regions(cam, bounds, 1.0f, GroundDisc{}, {}, &sel.drawn, &sel.drawn);
  expect_tiling(smooth, 640, 480);
  EXPECT_TRUE(hard.lit_outline.empty());
  const long outline = area(smooth.lit_outline), splats = outline + area(smooth.lit);
  EXPECT_EQ(splats, area(hard.lit));
  EXPECT_GT(outline, 0);
  EXPECT_LT(outline, splats / 2);
  // The sphere's centre (the middle of the image) is inside; its outline's leftmost and
  // rightmost points are in the outline tiles.
  EXPECT_TRUE(inside(smooth.lit, {320, 240}));
  for (float side : {-1.0f, 1.0f}) {
    float extreme = 320;
    for (const glm::vec3& c : sel.points.centers) {
      const glm::vec4 clip = cam.proj * cam.view * glm::vec4(c, 1.0f);
      const float x = (clip.x / clip.w * 0.5f + 0.5f) * 640;
      if (side * (x - extreme) > 0) extreme = x;
    }
    EXPECT_TRUE(inside(smooth.lit_outline, {extreme, 240}));
  }
}

// Two small spheres far apart: the tiles of the splats the light's view draws bound the
// ground under their shadows much more tightly than the frame's box, which spans the gap.
TEST(ShadingRegions, CastersBoundTheGroundShadowTighterThanTheBox) {
  SplatFrame frame = test::fibonacci_sphere(800, {-0.9f, 0.3f, 0}, 0.15f, {1, 1, 1});
  const SplatFrame other = test::fibonacci_sphere(800, {0.9f, 0.3f, -0.5f}, 0.15f, {1, 1, 1});
  frame.centers.insert(frame.centers.end(), other.centers.begin(), other.centers.end());
  frame.axis_u.insert(frame.axis_u.end(), other.axis_u.begin(), other.axis_u.end());
  frame.axis_v.insert(frame.axis_v.end(), other.axis_v.begin(), other.axis_v.end());
  frame.colors.insert(frame.colors.end(), other.colors.begin(), other.colors.end());
  const Bounds bounds = frame_bounds(frame);
  const glm::vec3 eye(0, 1.2f, 3.0f);
  const View cam = view_of(bounds, eye);
  const glm::vec3 light_dir(-0.5f, -1, -0.45f);
  const View light = light_view(light_dir, bounds, 512);
  SplatSelection seen, casting;
  select_front_facing_perspective(frame, 0, frame.centers.size(), eye, cam, 1.0f, seen);
  select_front_facing_orthographic(frame, 0, frame.centers.size(), light_dir, light, 1.0f, casting);
  const float texel = 2 * bounds.radius / 512;
  GroundDisc ground{true, {0, 0, 0}, {0, 1, 0}, {0, 0, 0}, 4 * bounds.radius};
  const ShadowFootprint box{true, light, 1.5f * texel, texel};
  ShadowFootprint tiles = box;
  tiles.casters = &casting.drawn;
  const ShadingRegions loose = shading_regions(cam, bounds, 1.0f, ground, box, &seen.drawn);
  const ShadingRegions tight = shading_regions(cam, bounds, 1.0f, ground, tiles, &seen.drawn);
  expect_tiling(loose, 320, 240);
  expect_tiling(tight, 320, 240);
  EXPECT_GT(area(tight.ground_shadowed), 0);
  EXPECT_LT(area(tight.ground_shadowed), area(loose.ground_shadowed) / 2);
  EXPECT_EQ(area(tight.shadowed), area(loose.shadowed));  // the same splats' tiles
}

}  // namespace
}  // namespace pba
