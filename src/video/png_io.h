// PNG files via libpng: frames, golden images and diff images.
#pragma once

#include <cstddef>  // util/image.h uses size_t without including it
#include <string>

#include "util/image.h"

namespace pba {

// Writes 8-bit RGBA, via a temporary name in the same directory and rename(). InputError if the
// directory cannot be written, InternalError (naming the path) if writing fails. `dpi` > 0 is
// recorded as the image's physical resolution (the pHYs chunk), its size in print.
void write_png(const std::string& path, const Image& image, int dpi = 0);

// Reads any PNG libpng reads (gray, gray+alpha, RGB, RGBA, palette, 1..16 bits) as 8-bit RGBA;
// missing alpha becomes 255, 16-bit samples are rounded to 8 bits, gamma is not applied.
// InputError naming the file if it is missing, not a PNG, truncated or corrupt.
Image read_png(const std::string& path);

}  // namespace pba
