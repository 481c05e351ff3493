#include "render/supersample.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pba {
namespace {

float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::uint8_t linear_to_srgb8(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  const float e = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(255.0f * e));
}

}  // namespace

int supersample_scale(int samples) {
  return samples == 1 ? 1 : samples == 4 ? 2 : samples == 16 ? 4 : 0;
}

Image downsample_bottom_up(const std::uint8_t* pixels, int width, int height, int scale) {
  static const std::array<float, 256> linear = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = srgb_to_linear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  Image image(width / scale, height / scale);
  const size_t row = static_cast<size_t>(width) * 4;
  if (scale == 1) {
    for (int y = 0; y < height; ++y)
      std::copy_n(&pixels[static_cast<size_t>(height - 1 - y) * row], row, image.pixel(0, y));
    return image;
  }
  const float inv = 1.0f / static_cast<float>(scale * scale);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      float sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < scale; ++dy) {
        const std::uint8_t* p =
            &pixels[static_cast<size_t>(height - 1 - (y * scale + dy)) * row + x * scale * 4];
        for (int dx = 0; dx < scale; ++dx, p += 4) {
          for (int c = 0; c < 3; ++c) sum[c] += linear[p[c]];
          sum[3] += p[3];
        }
      }
      std::uint8_t* out = image.pixel(x, y);
      for (int c = 0; c < 3; ++c) out[c] = linear_to_srgb8(sum[c] * inv);
      out[3] = static_cast<std::uint8_t>(std::lround(sum[3] * inv));
    }
  return image;
}

}  // namespace pba
