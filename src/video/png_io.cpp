#include "video/png_io.h"

#include <png.h>

#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "util/error.h"
#include "video/atomic_file.h"

namespace pba {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors through a callback that must not return; it longjmps back to the
// setjmp in run_guarded with the message kept here.
struct PngErrorState {
  std::jmp_buf jump;
  char message[256] = {};
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", msg ? msg : "unknown error");
  std::longjmp(state->jump, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // ancillary-chunk problems: ignore

// Kept free of objects with destructors, so the longjmp skips none. Returns false on error.
bool read_guarded(png_structp png, png_infop info, std::FILE* file, PngErrorState& state,
                  Image& out, std::vector<png_bytep>& rows) {
  if (setjmp(state.jump)) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  const int color = png_get_color_type(png, info);
  if (w > 32768 || h > 32768) png_error(png, "image larger than 32768x32768");
  // Normalise everything to 8-bit RGBA.
  png_set_expand(png);  // palette -> RGB, gray < 8 bit -> 8 bit, tRNS -> alpha
  png_set_scale_16(png);
  if (color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (!(color & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
    png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<size_t>(w) * 4)
    png_error(png, "unexpected row layout after conversion to RGBA");
  out.width = static_cast<int>(w);
  out.height = static_cast<int>(h);
  out.rgba.assign(static_cast<size_t>(w) * h * 4, 0);
  rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y) rows[y] = out.pixel(0, static_cast<int>(y));
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  return true;
}

bool write_guarded(png_structp png, png_infop info, std::FILE* file, PngErrorState& state,
                   const Image& image, std::vector<png_bytep>& rows, int dpi) {
  if (setjmp(state.jump)) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB_ALPHA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (dpi > 0) {
    const auto per_metre = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
    png_set_pHYs(png, info, per_metre, per_metre, PNG_RESOLUTION_METER);
  }
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

Image read_png(const std::string& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError("cannot open PNG '" + path + "': " + std::strerror(errno));
  png_byte sig[8] = {};
  if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    throw InputError("'" + path + "' is not a PNG file");

  PngErrorState state;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw InternalError("libpng: out of memory reading '" + path + "'");
  }
  Image image;
  std::vector<png_bytep> rows;
  const bool ok = read_guarded(png, info, file.get(), state, image, rows);
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw InputError("cannot read PNG '" + path + "': " + state.message);
  return image;
}

void write_png(const std::string& path, const Image& image, int dpi) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw InternalError("write_png '" + path + "': inconsistent image " +
                        std::to_string(image.width) + "x" + std::to_string(image.height));
  check_output_directory(path);
  TemporaryFile temp(path);
  FilePtr file(std::fopen(temp.path().c_str(), "wb"));
  if (!file)
    throw_cannot_create("cannot write PNG '" + path + "' (temporary file '" + temp.path() + "')",
                        errno);

  PngErrorState state;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw InternalError("libpng: out of memory writing '" + path + "'");
  }
  std::vector<png_bytep> rows(static_cast<size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<size_t>(y)] = const_cast<png_bytep>(image.pixel(0, y));  // libpng API
  const bool ok = write_guarded(png, info, file.get(), state, image, rows, dpi);
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(file.release()) == 0;
  if (!ok || !closed)
    throw InternalError("cannot write PNG '" + path +
                        "': " + (ok ? std::string(std::strerror(errno)) : state.message));
  temp.commit();
}

}  // namespace pba
