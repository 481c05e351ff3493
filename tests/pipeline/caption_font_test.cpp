// Figure captions through FreeType: sizes follow the pixel size, ink is anti-aliased and lands
// where the text is, and a transparent canvas gets the ink's colour with coverage as alpha.
#include "pipeline/caption_font.h"

#include <gtest/gtest.h>

namespace pba {
namespace {

TEST(CaptionFont, SizesFollowThePixelSize) {
  TextStyle small, large;
  small.pixel_size = 12;
  large.pixel_size = 36;
  const int w12 = text_width("t = 1.00 s", small), w36 = text_width("t = 1.00 s", large);
  EXPECT_GT(w12, 30);
  EXPECT_NEAR(static_cast<double>(w36) / w12, 3.0, 0.3);
  EXPECT_NEAR(text_height(large), 1.16 * 36, 3);  // DejaVu Sans: ascender − descender ≈ 1.16 em
}

TEST(CaptionFont, InkIsAntiAliasedInsideTheTextBox) {
  Image im(200, 40);
  for (size_t i = 0; i < im.rgba.size(); ++i) im.rgba[i] = 255;  // white, opaque
  TextStyle style;
  style.pixel_size = 20;
  draw_text(im, 10, 5, "t = 2.5 s", style);
  const int w = text_width("t = 2.5 s", style), h = text_height(style);
  int black = 0, grey = 0, outside = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const int v = im.pixel(x, y)[0];
      const bool in_box = x >= 10 && x < 10 + w && y >= 5 && y < 5 + h;
      if (v == 255) continue;
      if (!in_box) ++outside;
      (v == 0 ? black : grey) += 1;
    }
  EXPECT_GT(black, 40);
  EXPECT_GT(grey, 40);  // smooth glyph edges, not a bitmap font
  EXPECT_EQ(outside, 0);
}

TEST(CaptionFont, TransparentCanvasGetsInkColourAndCoverageAlpha) {
  Image im(60, 30);  // all zero: transparent
  TextStyle style;
  style.pixel_size = 18;
  style.rgba[0] = 200;
  draw_text(im, 2, 2, "10", style);
  int inked = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const std::uint8_t* p = im.pixel(x, y);
      if (p[3] == 0) continue;
      ++inked;
      EXPECT_EQ(p[0], 200);  // straight alpha: the colour is the ink's wherever there is any
      EXPECT_EQ(p[1], 0);
    }
  EXPECT_GT(inked, 30);
}

}  // namespace
}  // namespace pba
