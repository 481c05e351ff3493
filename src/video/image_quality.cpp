#include "video/image_quality.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "util/error.h"

namespace pba {
namespace {

void check_same_size(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw InputError("images differ in size: " + std::to_string(a.width) + "x" +
                     std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                     std::to_string(b.height));
}

// Separable Gaussian blur of `v` (w × h), the kernel renormalized where the border cuts it.
std::vector<double> blur(const std::vector<double>& v, int w, int h) {
  constexpr int kRadius = 5;
  constexpr double kSigma = 1.5;
  std::array<double, 2 * kRadius + 1> k{};
  for (int i = -kRadius; i <= kRadius; ++i)
    k[i + kRadius] = std::exp(-i * i / (2 * kSigma * kSigma));
  auto pass = [&](const std::vector<double>& in, bool horizontal) {
    std::vector<double> out(in.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double sum = 0, weight = 0;
        for (int i = -kRadius; i <= kRadius; ++i) {
          const int xx = horizontal ? x + i : x, yy = horizontal ? y : y + i;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          sum += k[i + kRadius] * in[static_cast<size_t>(yy) * w + xx];
          weight += k[i + kRadius];
        }
        out[static_cast<size_t>(y) * w + x] = sum / weight;
      }
    return out;
  };
  return pass(pass(v, true), false);
}

}  // namespace

std::vector<float> luma(const Image& image) {
  std::vector<float> y(static_cast<size_t>(image.width) * image.height);
  for (size_t i = 0; i < y.size(); ++i) {
    const std::uint8_t* p = &image.rgba[4 * i];
    y[i] = 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2];
  }
  return y;
}

namespace {

double psnr_of(double squared_sum, long pixels) {
  const double mse = squared_sum / (3.0 * static_cast<double>(std::max(pixels, 1L)));
  return mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse);
}

double squared_difference(const Image& a, const Image& b, int x, int y) {
  double sum = 0;
  for (int c = 0; c < 3; ++c) {
    const double d = a.pixel(x, y)[c] - b.pixel(x, y)[c];
    sum += d * d;
  }
  return sum;
}

}  // namespace

double psnr_db(const Image& a, const Image& b, const PixelBox& box) {
  check_same_size(a, b);
  double sum = 0;
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) sum += squared_difference(a, b, x, y);
  return psnr_of(sum, box.area());
}

double psnr_db(const Image& a, const Image& b, const std::vector<std::uint8_t>& mask) {
  check_same_size(a, b);
  PBA_CHECK_EQ(mask.size(), static_cast<size_t>(a.width) * a.height);
  double sum = 0;
  long pixels = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (mask[static_cast<size_t>(y) * a.width + x]) {
        sum += squared_difference(a, b, x, y);
        ++pixels;
      }
  return psnr_of(sum, pixels);
}

double ssim(const Image& a, const Image& b, const PixelBox& box) {
  check_same_size(a, b);
  // The statistics over the box plus the window radius, so windows see real neighbours.
  const int x0 = std::max(box.x0 - 5, 0), y0 = std::max(box.y0 - 5, 0);
  const int x1 = std::min(box.x1 + 5, a.width), y1 = std::min(box.y1 + 5, a.height);
  const int w = x1 - x0, h = y1 - y0;
  if (w <= 0 || h <= 0) return 1;
  const std::vector<float> la = luma(a), lb = luma(b);
  std::vector<double> pa(static_cast<size_t>(w) * h), pb(pa.size()), aa(pa.size()), bb(pa.size()),
      ab(pa.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const size_t j = static_cast<size_t>(y + y0) * a.width + (x + x0);
      pa[i] = la[j];
      pb[i] = lb[j];
      aa[i] = pa[i] * pa[i];
      bb[i] = pb[i] * pb[i];
      ab[i] = pa[i] * pb[i];
    }
  const std::vector<double> ma = blur(pa, w, h), mb = blur(pb, w, h), saa = blur(aa, w, h),
                            sbb = blur(bb, w, h), sab = blur(ab, w, h);
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
  double sum = 0;
  for (int y = box.y0; y < box.y1; ++y)
    for (int x = box.x0; x < box.x1; ++x) {
      const size_t i = static_cast<size_t>(y - y0) * w + (x - x0);
      const double va = saa[i] - ma[i] * ma[i], vb = sbb[i] - mb[i] * mb[i],
                   cov = sab[i] - ma[i] * mb[i];
      sum += (2 * ma[i] * mb[i] + c1) * (2 * cov + c2) /
             ((ma[i] * ma[i] + mb[i] * mb[i] + c1) * (va + vb + c2));
    }
  return sum / std::max(box.area(), 1);
}

int count_speckles(const Image& image, const std::vector<std::uint8_t>& mask, float threshold,
                   std::vector<std::uint8_t>* speckles) {
  PBA_CHECK_EQ(mask.size(), static_cast<size_t>(image.width) * image.height);
  const std::vector<float> l = luma(image);
  if (speckles) speckles->assign(mask.size(), 0);
  int count = 0;
  std::vector<float> window;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const size_t i = static_cast<size_t>(y) * image.width + x;
      if (!mask[i]) continue;
      window.clear();
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < image.width && yy < image.height)
            window.push_back(l[static_cast<size_t>(yy) * image.width + xx]);
        }
      auto mid = window.begin() + static_cast<std::ptrdiff_t>(window.size() / 2);
      std::nth_element(window.begin(), mid, window.end());
      if (*mid - l[i] > threshold) {
        ++count;
        if (speckles) (*speckles)[i] = 255;
      }
    }
  return count;
}

std::vector<std::uint8_t> foreground_mask(const Image& image, const std::uint8_t background[3]) {
  std::vector<std::uint8_t> set(static_cast<size_t>(image.width) * image.height);
  for (size_t i = 0; i < set.size(); ++i) {
    const std::uint8_t* p = &image.rgba[4 * i];
    set[i] = p[0] != background[0] || p[1] != background[1] || p[2] != background[2];
  }
  return set;
}

std::vector<std::uint8_t> erode(const std::vector<std::uint8_t>& mask, int w, int h, int radius) {
  std::vector<std::uint8_t> out(mask.size(), 0);
  for (int y = radius; y < h - radius; ++y)
    for (int x = radius; x < w - radius; ++x) {
      bool all = true;
      for (int dy = -radius; dy <= radius && all; ++dy)
        for (int dx = -radius; dx <= radius && all; ++dx)
          all = mask[static_cast<size_t>(y + dy) * w + (x + dx)] != 0;
      out[static_cast<size_t>(y) * w + x] = all;
    }
  return out;
}

PixelBox mask_bounds(const std::vector<std::uint8_t>& mask, int width, int height, int margin) {
  PixelBox b{width, height, 0, 0};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (mask[static_cast<size_t>(y) * width + x]) {
        b.x0 = std::min(b.x0, x);
        b.y0 = std::min(b.y0, y);
        b.x1 = std::max(b.x1, x + 1);
        b.y1 = std::max(b.y1, y + 1);
      }
  if (b.x1 <= b.x0) return {};
  return {std::max(b.x0 - margin, 0), std::max(b.y0 - margin, 0), std::min(b.x1 + margin, width),
          std::min(b.y1 + margin, height)};
}

}  // namespace pba
