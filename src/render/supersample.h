// Supersampling: the renderer draws scale × scale samples per pixel and box-filters them in
// linear RGB (the frame is sRGB encoded; averaging the encoded values would darken edges).
#pragma once

#include <cstdint>

#include "util/image.h"

namespace pba {

// Samples per pixel 1, 4 or 16 -> 1, 2 or 4 samples per side; 0 for any other count.
int supersample_scale(int samples);

// `pixels`: RGBA8 sRGB, width × height, rows bottom-up (as glReadPixels gives them). Returns
// the (width / scale) × (height / scale) image, rows top-down, each pixel the linear mean of
// its scale × scale block, encoded back to sRGB (alpha: the plain mean).
Image downsample_bottom_up(const std::uint8_t* pixels, int width, int height, int scale);

}  // namespace pba
