#include "video/png_io.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "util/error.h"
#include "video_test_util.h"

namespace pba {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;

// Writes a PNG in a format write_png never produces, with libpng's simplified API.
void write_with_libpng(const std::string& path, int w, int h, png_uint_32 format,
                       const std::vector<std::uint8_t>& pixels, const void* colormap = nullptr,
                       int colormap_entries = 0) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(w);
  img.height = static_cast<png_uint_32>(h);
  img.format = format;
  img.colormap_entries = static_cast<png_uint_32>(colormap_entries);
  ASSERT_TRUE(png_image_write_to_file(&img, path.c_str(), 0, pixels.data(), 0, colormap))
      << img.message;
}

// A 16-bit RGB PNG, written with the classic API (the simplified one would treat it as linear).
void write_rgb16(const std::string& path, int w, int h, const std::vector<std::uint16_t>& rgb) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, w, h, 16, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<std::uint8_t> row(static_cast<size_t>(w) * 6);
  for (int y = 0; y < h; ++y) {
    for (int i = 0; i < w * 3; ++i) {  // PNG samples are big-endian
      const std::uint16_t v = rgb[static_cast<size_t>(y) * w * 3 + i];
      row[i * 2] = static_cast<std::uint8_t>(v >> 8);
      row[i * 2 + 1] = static_cast<std::uint8_t>(v & 0xff);
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

TEST(Png, RoundTripIsBitExactIncludingAlpha) {
  ScratchDir dir;
  Image img = test::noise_frame(33, 17, 3);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = static_cast<std::uint8_t>(i * 7);
  const std::string path = dir.file("round.png");
  write_png(path, img);
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 33);
  EXPECT_EQ(back.height, 17);
  EXPECT_TRUE(back.rgba == img.rgba);
  // Only the final file remains: the temporary was renamed.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(Png, RowZeroIsTheTopRow) {
  ScratchDir dir;
  Image img(2, 2);
  img.pixel(0, 0)[0] = 255;  // top-left red
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  const std::string path = dir.file("top.png");
  write_png(path, img);
  // libpng's simplified reader is an independent decoder.
  png_image check{};
  check.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&check, path.c_str()));
  check.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(check));
  ASSERT_TRUE(png_image_finish_read(&check, nullptr, px.data(), 0, nullptr));
  EXPECT_EQ(px[0], 255);
  EXPECT_EQ(px[8], 0);
}

TEST(Png, ReadsRgb) {
  ScratchDir dir;
  const std::string path = dir.file("rgb.png");
  write_with_libpng(path, 3, 2, PNG_FORMAT_RGB,
                    {10, 20, 30, 40, 50, 60, 70, 80, 90,  //
                     1, 2, 3, 4, 5, 6, 7, 8, 9});
  const Image img = read_png(path);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  const std::vector<std::uint8_t> want = {10, 20, 30, 255, 40, 50, 60, 255, 70, 80, 90, 255,
                                          1,  2,  3,  255, 4,  5,  6,  255, 7,  8,  9,  255};
  EXPECT_EQ(img.rgba, want);
}

TEST(Png, ReadsGray) {
  ScratchDir dir;
  const std::string path = dir.file("gray.png");
  write_with_libpng(path, 2, 2, PNG_FORMAT_GRAY, {0, 100, 200, 255});
  const Image img = read_png(path);
  ASSERT_EQ(img.width, 2);
  const std::vector<std::uint8_t> want = {0,   0,   0,   255, 100, 100, 100, 255,
                                          200, 200, 200, 255, 255, 255, 255, 255};
  EXPECT_EQ(img.rgba, want);
}

TEST(Png, ReadsPaletteWithTransparency) {
  ScratchDir dir;
  const std::string path = dir.file("palette.png");
  const std::uint8_t colormap[] = {255, 0, 0, 255, 0, 0, 255, 128};  // RGBA entries
  write_with_libpng(path, 2, 1, PNG_FORMAT_RGBA_COLORMAP, {1, 0}, colormap, 2);
  const Image img = read_png(path);
  ASSERT_EQ(img.width, 2);
  const std::vector<std::uint8_t> want = {0, 0, 255, 128, 255, 0, 0, 255};
  EXPECT_EQ(img.rgba, want);
}

TEST(Png, Reads16BitAsRounded8Bit) {
  ScratchDir dir;
  const std::string path = dir.file("deep.png");
  write_rgb16(path, 2, 1, {0, 65535, 0x8000, 0x1234, 0xff00, 0x00ff});
  const Image img = read_png(path);
  ASSERT_EQ(img.width, 2);
  // v * 255 / 65535, rounded: 0x8000 -> 128, 0x1234 -> 18, 0xff00 -> 254, 0x00ff -> 1.
  const std::vector<std::uint8_t> want = {0, 255, 128, 255, 18, 254, 1, 255};
  EXPECT_EQ(img.rgba, want);
}

TEST(Png, TruncatedOrGarbageIsInputError) {
  ScratchDir dir;
  const std::string good = dir.file("good.png");
  write_png(good, test::noise_frame(40, 40, 0));
  const auto bytes = test::read_bytes(good);

  const std::string truncated = dir.file("truncated.png");
  {
    FILE* f = std::fopen(truncated.c_str(), "wb");
    std::fwrite(bytes.data(), 1, bytes.size() / 2, f);
    std::fclose(f);
  }
  try {
    read_png(truncated);
    FAIL() << "truncated PNG was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(truncated), std::string::npos) << e.what();
  }

  const std::string garbage = dir.file("garbage.png");
  {
    FILE* f = std::fopen(garbage.c_str(), "wb");
    std::fputs("GIF89a definitely not a png", f);
    std::fclose(f);
  }
  EXPECT_THROW(read_png(garbage), InputError);

  // A valid signature followed by a corrupt header chunk.
  const std::string corrupt = dir.file("corrupt.png");
  {
    std::vector<char> c(bytes.begin(), bytes.begin() + 40);
    c[20] ^= 0x55;  // inside IHDR: the CRC no longer matches
    FILE* f = std::fopen(corrupt.c_str(), "wb");
    std::fwrite(c.data(), 1, c.size(), f);
    std::fclose(f);
  }
  EXPECT_THROW(read_png(corrupt), InputError);
  EXPECT_THROW(read_png(dir.file("missing.png")), InputError);
}

TEST(Png, WriteToUnwritablePlaceIsInputError) {
  ScratchDir dir;
  const std::string regular = dir.file("file");
  std::fclose(std::fopen(regular.c_str(), "w"));
  EXPECT_THROW(write_png(regular + "/x.png", test::noise_frame(4, 4, 0)), InputError);
  EXPECT_THROW(write_png("/proc/pba_png_test.png", test::noise_frame(4, 4, 0)), InputError);
  EXPECT_FALSE(fs::exists("/proc/pba_png_test.png"));
}

}  // namespace
}  // namespace pba
