#include "pipeline/figure_vector.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>

#include "util/error.h"
#include "video/atomic_file.h"

namespace pba {
namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Surface = std::unique_ptr<cairo_surface_t, Deleter<cairo_surface_t, cairo_surface_destroy>>;
using Context = std::unique_ptr<cairo_t, Deleter<cairo_t, cairo_destroy>>;
using FontFace =
    std::unique_ptr<cairo_font_face_t, Deleter<cairo_font_face_t, cairo_font_face_destroy>>;

void check(cairo_status_t status, const std::string& what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InternalError("cairo: " + what + ": " + cairo_status_to_string(status));
}

// The caption font as a cairo face. Cairo caches faces past their last use, so the FreeType
// face is freed by the cairo face's own destructor, and the FreeType library lives as long as
// the process.
FontFace caption_face() {
  static FT_Library library = [] {
    FT_Library l = nullptr;
    if (FT_Init_FreeType(&l) != 0) throw InternalError("FreeType: cannot initialise");
    return l;
  }();
  FT_Face ft = nullptr;
  if (FT_New_Face(library, kCaptionFontPath, 0, &ft) != 0)
    throw InternalError(std::string("cannot load the caption font ") + kCaptionFontPath +
                        " (Debian package fonts-dejavu-core; scripts/setup installs it)");
  FontFace face(cairo_ft_font_face_create_for_ft_face(ft, 0));
  static const cairo_user_data_key_t key{};
  const cairo_status_t status = cairo_font_face_set_user_data(
      face.get(), &key, ft, [](void* f) { FT_Done_Face(static_cast<FT_Face>(f)); });
  if (status != CAIRO_STATUS_SUCCESS) FT_Done_Face(ft);
  check(status, "caption font");
  return face;
}

// Straight sRGB RGBA as cairo's premultiplied native-endian ARGB32.
Surface argb_image(const Image& image) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height));
  check(cairo_surface_status(s.get()), "panel image");
  cairo_surface_flush(s.get());
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      const std::uint32_t a = p[3];
      auto pre = [a](std::uint8_t c) { return (c * a + 127) / 255; };
      row[x] = a << 24 | pre(p[0]) << 16 | pre(p[1]) << 8 | pre(p[2]);
    }
  }
  cairo_surface_mark_dirty(s.get());
  return s;
}

void draw_sheet(cairo_t* cr, const FigureSheet& sheet) {
  if (sheet.paper[3] > 0) {
    cairo_set_source_rgba(cr, sheet.paper[0] / 255.0, sheet.paper[1] / 255.0,
                          sheet.paper[2] / 255.0, sheet.paper[3] / 255.0);
    cairo_paint(cr);
  }
  const FigureLayout& l = sheet.layout;
  for (std::size_t k = 0; k < sheet.panels.size(); ++k) {
    const Surface panel = argb_image(sheet.panels[k]);
    cairo_set_source_surface(cr, panel.get(), l.panel_x(static_cast<int>(k)), 0);
    cairo_paint(cr);
  }
  if (sheet.captions.empty()) return;
  const FontFace face = caption_face();
  cairo_set_font_face(cr, face.get());
  cairo_set_font_size(cr, sheet.ink.pixel_size);
  const std::uint8_t* ink = sheet.ink.rgba;
  cairo_set_source_rgba(cr, ink[0] / 255.0, ink[1] / 255.0, ink[2] / 255.0, ink[3] / 255.0);
  cairo_font_extents_t font;
  cairo_font_extents(cr, &font);
  // As compose_figure: the line's top a quarter em under the panels, centred under each.
  const double baseline = l.panel_height + sheet.ink.pixel_size / 4 + font.ascent;
  for (std::size_t k = 0; k < sheet.captions.size(); ++k) {
    const std::string& text = sheet.captions[k];
    cairo_text_extents_t extents;
    cairo_text_extents(cr, text.c_str(), &extents);
    cairo_move_to(cr, l.panel_x(static_cast<int>(k)) + (l.panel_width - extents.x_advance) / 2,
                  baseline);
    cairo_show_text(cr, text.c_str());
  }
}

// Cairo stamps a PDF with the time it was written; with SOURCE_DATE_EPOCH set (the
// reproducible-builds convention) that time is the given one, so a regenerated figure keeps its
// bytes.
void set_pdf_metadata(cairo_surface_t* surface) {
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "pba figure");
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (epoch == nullptr || *epoch == '\0') return;
  char* end = nullptr;
  const std::time_t t = static_cast<std::time_t>(std::strtoll(epoch, &end, 10));
  std::tm utc{};
  if (*end != '\0' || gmtime_r(&t, &utc) == nullptr)
    throw InputError("SOURCE_DATE_EPOCH: expected seconds since 1970, got '" + std::string(epoch) +
                     "'");
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, date);
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_MOD_DATE, date);
}

}  // namespace

void write_vector_figure(const std::string& path, bool svg, const FigureSheet& sheet, int dpi) {
  const double pt = dpi > 0 ? 72.0 / dpi : 1.0;
  const double w = sheet.width * pt, h = sheet.height * pt;
  TemporaryFile out(path);
  {
    Surface surface(svg ? cairo_svg_surface_create(out.path().c_str(), w, h)
                        : cairo_pdf_surface_create(out.path().c_str(), w, h));
    check(cairo_surface_status(surface.get()), "cannot create " + out.path());
    if (svg)
      cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PT);
    else
      set_pdf_metadata(surface.get());
    const Context cr(cairo_create(surface.get()));
    cairo_scale(cr.get(), pt, pt);
    draw_sheet(cr.get(), sheet);
    check(cairo_status(cr.get()), "drawing " + path);
    cairo_surface_finish(surface.get());  // writes the file
    check(cairo_surface_status(surface.get()), "writing " + out.path());
  }
  out.commit();
}

}  // namespace pba
