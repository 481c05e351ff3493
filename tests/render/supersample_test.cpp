// Supersampling: samples per pixel -> scale, and the box filter in linear RGB.
#include <gtest/gtest.h>

#include <vector>

#include "render/splat_renderer.h"
#include "render/supersample.h"
#include "render_test_util.h"

namespace pba {
namespace {

TEST(Supersample, ScaleOfEachSampleCount) {
  EXPECT_EQ(supersample_scale(1), 1);
  EXPECT_EQ(supersample_scale(4), 2);
  EXPECT_EQ(supersample_scale(16), 4);
  EXPECT_EQ(supersample_scale(2), 0);
  EXPECT_EQ(supersample_scale(9), 0);
}

TEST(Supersample, AveragesInLinearRgbAndFlipsRows) {
  // 4×2 bottom-up: the bottom row's left block is half black, half white; the top row white.
  std::vector<std::uint8_t> px(4 * 2 * 4, 255);
  for (int x : {0, 1}) std::fill_n(&px[x * 4], 3, 0);  // bottom row, x = 0, 1: black
  const Image im = downsample_bottom_up(px.data(), 4, 2, 2);
  ASSERT_EQ(im.width, 2);
  ASSERT_EQ(im.height, 1);
  // Linear mean 0.5 is sRGB 188 (the encoded mean would be 128).
  EXPECT_EQ(im.pixel(0, 0)[0], 188);
  EXPECT_EQ(im.pixel(1, 0)[0], 255);
  EXPECT_EQ(im.pixel(0, 0)[3], 255);
}

// 16 samples: a sphere's outline gets intermediate values where one sample has none, and the
// image is the 4×4 block mean of the frame rendered at 4× the size without supersampling.
TEST(Supersample, SixteenSamplesSmoothTheOutline) {
  RenderSettings s = test::bare_settings(64, 48);
  s.background = {0, 0, 0};
  s.ambient = 1;  // a flat white disc on black: only the outline has levels in between
  s.specular = 0;
  s.lights = {DirectionalLight{{0, 0, -1}, {1, 1, 1}, 0}};
  SplatFrame frame;
  frame.sphere_centers = {{0, 0, 0}};
  frame.sphere_radii = {0.5f};
  frame.sphere_colors = {{1, 1, 1}};
  Camera camera;
  camera.position = {0, 0, 3};
  camera.target = {0, 0, 0};
  auto grey_levels = [](const Image& im) {
    int between = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const int r = im.pixel(x, y)[0];
        between += r > 10 && r < 225;
      }
    return between;
  };
  const Image one = SplatRenderer(s).render(frame, camera);
  s.samples = 16;
  const Image sixteen = SplatRenderer(s).render(frame, camera);
  EXPECT_GT(grey_levels(sixteen), 3 * grey_levels(one) + 20);
  EXPECT_EQ(sixteen.width, 64);
  EXPECT_EQ(sixteen.height, 48);
}

}  // namespace
}  // namespace pba
