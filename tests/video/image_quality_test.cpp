// The picture-quality measures: PSNR, SSIM, speckles, masks.
#include <gtest/gtest.h>

#include <cmath>

#include "video/image_quality.h"

namespace pba {
namespace {

Image flat(int w, int h, std::uint8_t v) {
  Image im(w, h);
  for (size_t i = 0; i < im.rgba.size(); ++i) im.rgba[i] = (i % 4 == 3) ? 255 : v;
  return im;
}

void set_grey(Image& im, int x, int y, std::uint8_t v) {
  for (int c = 0; c < 3; ++c) im.pixel(x, y)[c] = v;
}

TEST(ImageQuality, PsnrAndSsimOfEqualAndDifferentImages) {
  Image a = flat(32, 24, 100);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) set_grey(a, x, y, static_cast<std::uint8_t>(60 + 4 * x));
  const PixelBox all{0, 0, 32, 24};
  EXPECT_TRUE(std::isinf(psnr_db(a, a, all)));
  EXPECT_NEAR(ssim(a, a, all), 1.0, 1e-12);
  Image b = a;
  for (size_t i = 0; i < b.rgba.size(); ++i)
    if (i % 4 != 3) b.rgba[i] = static_cast<std::uint8_t>(b.rgba[i] + 10);
  EXPECT_NEAR(psnr_db(a, b, all), 20 * std::log10(255.0 / 10.0), 1e-9);  // MSE = 100
  // A constant offset keeps the structure: SSIM drops only through the luminance term.
  EXPECT_GT(ssim(a, b, all), 0.9);
  // Noise destroys it.
  Image c = a;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x)
      if ((x * 7 + y * 13) % 3 == 0) set_grey(c, x, y, 0);
  EXPECT_LT(ssim(a, c, all), 0.5);
  // Only the box counts.
  EXPECT_TRUE(std::isinf(psnr_db(a, c, PixelBox{1, 0, 2, 1})));
}

TEST(ImageQuality, SpecklesAreDarkPixelsAgainstTheirMedianInsideTheMask) {
  Image im = flat(20, 20, 200);
  set_grey(im, 5, 5, 150);      // 50 darker: a speckle
  set_grey(im, 10, 10, 170);    // 30 darker: under the threshold
  set_grey(im, 15, 15, 100);    // a speckle outside the mask
  for (int y = 0; y < 20; ++y)  // a dark line 3 px wide is an edge, not a speckle
    for (int x = 0; x < 3; ++x) set_grey(im, 16 + x, y, 20);
  std::vector<std::uint8_t> mask(400, 1);
  mask[15 * 20 + 15] = 0;
  std::vector<std::uint8_t> marks;
  EXPECT_EQ(count_speckles(im, mask, 40, &marks), 1);
  EXPECT_EQ(marks[5 * 20 + 5], 255);
  // A thin dark streak one pixel wide is counted pixel by pixel.
  for (int x = 2; x < 12; ++x) set_grey(im, x, 2, 120);
  EXPECT_EQ(count_speckles(im, mask, 40), 11);
}

TEST(ImageQuality, MaskErosionAndBounds) {
  Image im = flat(12, 10, 0);
  for (int y = 2; y < 8; ++y)
    for (int x = 3; x < 9; ++x) set_grey(im, x, y, 255);
  const std::uint8_t black[3] = {0, 0, 0};
  const std::vector<std::uint8_t> m = foreground_mask(im, black);
  const PixelBox b = mask_bounds(m, 12, 10, 1);
  EXPECT_EQ(b.x0, 2);
  EXPECT_EQ(b.y0, 1);
  EXPECT_EQ(b.x1, 10);
  EXPECT_EQ(b.y1, 9);
  const std::vector<std::uint8_t> e = erode(m, 12, 10, 2);
  int set = 0;
  for (std::uint8_t v : e) set += v;
  EXPECT_EQ(set, 2 * 2);  // the 6×6 square shrinks to 2×2
  EXPECT_EQ(mask_bounds(std::vector<std::uint8_t>(120, 0), 12, 10, 3).area(), 0);
}

}  // namespace
}  // namespace pba
