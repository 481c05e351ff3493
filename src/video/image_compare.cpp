#include "video/image_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "util/error.h"

namespace pba {

namespace {

std::string size_of(const Image& img) {
  return std::to_string(img.width) + "x" + std::to_string(img.height);
}

void check_consistent(const Image& img, const char* which) {
  if (img.width < 0 || img.height < 0 ||
      img.rgba.size() != static_cast<size_t>(img.width) * img.height * 4)
    throw InputError(std::string("compare_images: image ") + which + " (" + size_of(img) +
                     ") has " + std::to_string(img.rgba.size()) + " bytes");
}

}  // namespace

ImageDiff compare_images(const Image& a, const Image& b, int threshold) {
  check_consistent(a, "A");
  check_consistent(b, "B");
  if (a.width != b.width || a.height != b.height)
    throw InputError("cannot compare images of different sizes: " + size_of(a) + " and " +
                     size_of(b));

  ImageDiff d;
  d.diff = Image(a.width, a.height);
  const size_t pixels = static_cast<size_t>(a.width) * a.height;
  double sum_sq = 0;  // exact: integers well below 2^53
  size_t over = 0;
  for (size_t i = 0; i < pixels; ++i) {
    const std::uint8_t* pa = &a.rgba[i * 4];
    const std::uint8_t* pb = &b.rgba[i * 4];
    int m = 0;
    for (int c = 0; c < 3; ++c) {
      const int delta = std::abs(int(pa[c]) - int(pb[c]));
      m = std::max(m, delta);
      sum_sq += double(delta) * delta;
    }
    d.max_abs_diff = std::max(d.max_abs_diff, m);
    std::uint8_t* out = &d.diff.rgba[i * 4];
    if (m > threshold) {
      ++over;
      // Even a 1-level difference must stand out; 64 levels and more are full red.
      out[0] = static_cast<std::uint8_t>(std::min(255, 96 + m * 159 / 64));
      out[1] = out[2] = 0;
    } else {
      const int grey = (77 * pa[0] + 150 * pa[1] + 29 * pa[2]) >> 8;  // BT.601 luma
      out[0] = out[1] = out[2] = static_cast<std::uint8_t>(grey / 3);
    }
    out[3] = 255;
  }
  if (pixels > 0) d.fraction_over = double(over) / double(pixels);
  const double mse = pixels > 0 ? sum_sq / (3.0 * double(pixels)) : 0.0;
  d.psnr_db =
      mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / mse);
  return d;
}

}  // namespace pba
