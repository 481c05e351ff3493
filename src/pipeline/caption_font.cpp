#include "pipeline/caption_font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace pba {
namespace {

// One FreeType library and face per call: captions are a few short strings per figure.
class Face {
 public:
  explicit Face(int pixel_size) {
    if (FT_Init_FreeType(&library_) != 0) throw InternalError("FreeType: cannot initialise");
    if (FT_New_Face(library_, kCaptionFontPath, 0, &face_) != 0) {
      FT_Done_FreeType(library_);
      throw InternalError(std::string("cannot load the caption font ") + kCaptionFontPath +
                          " (Debian package fonts-dejavu-core; scripts/setup installs it)");
    }
    FT_Set_Pixel_Sizes(face_, 0, static_cast<FT_UInt>(std::max(pixel_size, 1)));
  }
  ~Face() {
    FT_Done_Face(face_);
    FT_Done_FreeType(library_);
  }
  Face(const Face&) = delete;
  Face& operator=(const Face&) = delete;

  // Renders the glyph of `c` into the face's slot (8-bit coverage).
  const FT_GlyphSlotRec& glyph(unsigned char c) {
    if (FT_Load_Char(face_, c, FT_LOAD_RENDER) != 0)
      throw InternalError("FreeType: cannot render a glyph");
    return *face_->glyph;
  }
  int ascender() const { return static_cast<int>(face_->size->metrics.ascender >> 6); }
  int height() const {
    return static_cast<int>((face_->size->metrics.ascender - face_->size->metrics.descender) >> 6);
  }

 private:
  FT_Library library_ = nullptr;
  FT_Face face_ = nullptr;
};

}  // namespace

int text_width(const std::string& text, const TextStyle& style) {
  Face face(style.pixel_size);
  long advance = 0;
  for (unsigned char c : text) advance += face.glyph(c).advance.x;
  return static_cast<int>((advance + 63) >> 6);
}

int text_height(const TextStyle& style) {
  return Face(style.pixel_size).height();
}

void draw_text(Image& image, int x, int y, const std::string& text, const TextStyle& style) {
  Face face(style.pixel_size);
  long pen = static_cast<long>(x) << 6;
  const int baseline = y + face.ascender();
  for (unsigned char c : text) {
    const FT_GlyphSlotRec& g = face.glyph(c);
    const FT_Bitmap& b = g.bitmap;
    const int left = static_cast<int>(pen >> 6) + g.bitmap_left, top = baseline - g.bitmap_top;
    for (unsigned row = 0; row < b.rows; ++row)
      for (unsigned col = 0; col < b.width; ++col) {
        const int px = left + static_cast<int>(col), py = top + static_cast<int>(row);
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        const float a = b.buffer[row * static_cast<unsigned>(b.pitch) + col] / 255.0f *
                        (style.rgba[3] / 255.0f);
        // Straight-alpha "over": ink of alpha a over the pixel.
        std::uint8_t* p = image.pixel(px, py);
        const float below = p[3] / 255.0f * (1 - a), out = a + below;
        if (out <= 0) continue;
        for (int k = 0; k < 3; ++k)
          p[k] = static_cast<std::uint8_t>(std::lround((style.rgba[k] * a + p[k] * below) / out));
        p[3] = static_cast<std::uint8_t>(std::lround(255 * out));
      }
    pen += g.advance.x;
  }
}

}  // namespace pba
