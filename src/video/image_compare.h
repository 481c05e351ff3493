// Compares two RGBA8 images for golden-image tests and `pba compare`. Alpha is IGNORED: only
// the R, G and B channels are compared (rendered frames are opaque; video drops alpha).
#pragma once

#include <cstddef>  // util/image.h uses size_t without including it

#include "util/image.h"

namespace pba {

struct ImageDiff {
  int max_abs_diff = 0;      // 0..255, max over pixels and the R, G, B channels
  double psnr_db = 0;        // 10 log10(255^2 / MSE), MSE over all R, G, B samples; inf if equal
  double fraction_over = 0;  // fraction of pixels with any channel |delta| > threshold
  Image diff;                // visualisation: A as dimmed grey, pixels over threshold in red
};

// InputError if the sizes differ (or an image's buffer does not match its size).
ImageDiff compare_images(const Image& a, const Image& b, int threshold);

}  // namespace pba
