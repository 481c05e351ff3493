// Picture-quality measures of a rendered frame against a reference (docs/render-quality.md):
// PSNR and SSIM over a rectangle, and a count of speckles (pixels much darker than their
// neighbourhood) inside a mask. All on the luma of the sRGB-encoded values (Rec. 601
// weights), as image-quality work usually measures them.
#pragma once

#include <cstddef>  // util/image.h uses size_t without including it
#include <cstdint>
#include <vector>

#include "util/image.h"

namespace pba {

struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // [x0, x1) × [y0, y1)
  int area() const { return (x1 - x0) * (y1 - y0); }
};

// 0.299 R + 0.587 G + 0.114 B per pixel, 0..255, row-major.
std::vector<float> luma(const Image& image);

// PSNR (dB) of the R, G, B samples inside `box`; inf when they are equal.
double psnr_db(const Image& a, const Image& b, const PixelBox& box);
// The same over the pixels with mask[i] != 0.
double psnr_db(const Image& a, const Image& b, const std::vector<std::uint8_t>& mask);

// Mean SSIM (Wang, Bovik, Sheikh & Simoncelli 2004: Gaussian window σ = 1.5 px truncated at
// 5 px, K1 = 0.01, K2 = 0.03, L = 255) of the luma over the pixels of `box`; the windows
// are cut at the image border.
double ssim(const Image& a, const Image& b, const PixelBox& box);

// Pixels with mask[i] != 0 whose luma is more than `threshold` (0..255) below the median of
// their 5×5 neighbourhood (cut at the image border). `speckles`, if given, gets 255 at each.
int count_speckles(const Image& image, const std::vector<std::uint8_t>& mask, float threshold,
                   std::vector<std::uint8_t>* speckles = nullptr);

// 1 where a pixel differs from `background` (8-bit RGB) in any channel.
std::vector<std::uint8_t> foreground_mask(const Image& image, const std::uint8_t background[3]);

// The pixels whose whole (2·radius + 1)² square is set (and lies in the image).
std::vector<std::uint8_t> erode(const std::vector<std::uint8_t>& mask, int width, int height,
                                int radius);

// The bounding box of the set pixels, grown by `margin` and cut to the image; empty if none.
PixelBox mask_bounds(const std::vector<std::uint8_t>& mask, int width, int height, int margin);

}  // namespace pba
