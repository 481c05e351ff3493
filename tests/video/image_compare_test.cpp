#include "video/image_compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "util/error.h"
#include "video_test_util.h"

namespace pba {
namespace {

TEST(ImageCompare, IdenticalImages) {
  const Image a = test::noise_frame(16, 12, 1);
  const ImageDiff d = compare_images(a, a, 0);
  EXPECT_EQ(d.max_abs_diff, 0);
  EXPECT_EQ(d.psnr_db, std::numeric_limits<double>::infinity());
  EXPECT_EQ(d.fraction_over, 0.0);
  EXPECT_EQ(d.diff.width, 16);
  EXPECT_EQ(d.diff.height, 12);
}

TEST(ImageCompare, SinglePixelChange) {
  const int w = 16, h = 12;
  const Image a = test::smooth_frame(w, h, 0);
  Image b = a;
  b.pixel(5, 7)[1] = static_cast<std::uint8_t>(a.pixel(5, 7)[1] + 10);
  const ImageDiff d = compare_images(a, b, 2);
  EXPECT_EQ(d.max_abs_diff, 10);
  EXPECT_DOUBLE_EQ(d.fraction_over, 1.0 / (w * h));
  // MSE over the R, G, B samples: one sample off by 10.
  const double mse = 100.0 / (3.0 * w * h);
  EXPECT_NEAR(d.psnr_db, 10 * std::log10(255.0 * 255.0 / mse), 1e-9);
  // The changed pixel is red in the visualisation, its neighbour grey.
  EXPECT_GT(d.diff.pixel(5, 7)[0], 96);
  EXPECT_EQ(d.diff.pixel(5, 7)[1], 0);
  EXPECT_EQ(d.diff.pixel(4, 7)[0], d.diff.pixel(4, 7)[1]);
  // At a threshold at or above the change nothing is over.
  EXPECT_EQ(compare_images(a, b, 10).fraction_over, 0.0);
  EXPECT_EQ(compare_images(a, b, 9).fraction_over, 1.0 / (w * h));
}

TEST(ImageCompare, AlphaIsIgnored) {
  const Image a = test::noise_frame(8, 8, 0);
  Image b = a;
  b.pixel(3, 3)[3] = 0;
  const ImageDiff d = compare_images(a, b, 0);
  EXPECT_EQ(d.max_abs_diff, 0);
  EXPECT_EQ(d.fraction_over, 0.0);
}

TEST(ImageCompare, SizeMismatchIsInputError) {
  EXPECT_THROW(compare_images(Image(4, 4), Image(4, 5), 0), InputError);
  Image broken(4, 4);
  broken.rgba.pop_back();
  EXPECT_THROW(compare_images(broken, Image(4, 4), 0), InputError);
}

}  // namespace
}  // namespace pba
