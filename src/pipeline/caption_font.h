// Figure captions ("t = 1.00 s") in DejaVu Sans (Debian's fonts-dejavu-core), rasterized by
// FreeType with anti-aliasing and kerning-free advance widths, blended onto the canvas.
#pragma once

#include <cstddef>  // util/image.h uses size_t without including it
#include <cstdint>
#include <string>

#include "util/image.h"

namespace pba {

// The font file; an InternalError names it when it cannot be loaded (an installation problem:
// scripts/setup installs fonts-dejavu-core).
constexpr const char* kCaptionFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct TextStyle {
  int pixel_size = 14;                    // the em height in pixels
  std::uint8_t rgba[4] = {0, 0, 0, 255};  // ink
};

// Width of `text` (sum of the advances) and the line height (ascender − descender) in pixels.
int text_width(const std::string& text, const TextStyle& style);
int text_height(const TextStyle& style);

// Draws `text` with the top of its line at y and its pen starting at x; clipped to the image.
// Ink is blended by the glyph coverage (into alpha too, so transparent canvases keep it).
void draw_text(Image& image, int x, int y, const std::string& text, const TextStyle& style);

}  // namespace pba
