// A 5x7 pixel bitmap font for figure labels ("t = 1.00 s", "frame 30"): digits, lower-case
// letters and a little punctuation, drawn at an integer scale. No font library needed.
#pragma once

#include <string>

#include "util/image.h"

namespace pba {

struct TextStyle {
  int scale = 2;                          // pixels per font pixel
  std::uint8_t rgba[4] = {0, 0, 0, 255};  // ink
};

// Width and height in pixels of `text` at `scale` (one font pixel of space between glyphs).
int text_width(const std::string& text, int scale);
int text_height(int scale);

// Draws `text` with its top-left corner at (x, y); clipped to the image. Characters without a
// glyph are drawn as a hollow box, so a missing glyph is visible rather than silent.
void draw_text(Image& image, int x, int y, const std::string& text, const TextStyle& style);

}  // namespace pba
