// Helpers shared by the video tests: a scratch directory and synthetic frames.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "util/image.h"

namespace pba::test {

// A fresh directory under the system temp dir, removed with everything in it.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "pba_video_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Smooth colour waves moving with t: compresses well, so lossy coding keeps a high PSNR.
inline Image smooth_frame(int w, int h, int t) {
  Image img(w, h);
  const double k = 2 * M_PI;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(128 + 90 * std::sin(k * (x + 2.0 * t) / w));
      p[1] = static_cast<std::uint8_t>(128 + 90 * std::cos(k * (y + 1.0 * t) / h));
      p[2] = static_cast<std::uint8_t>(128 + 60 * std::sin(k * (x + y - 1.5 * t) / (w + h)));
      p[3] = 255;
    }
  return img;
}

// Pseudo-random opaque noise that moves with t: the hardest case for lossless coding.
inline Image noise_frame(int w, int h, int t) {
  Image img(w, h);
  std::uint32_t s = 12345u + static_cast<std::uint32_t>(t) * 7919u;
  for (size_t i = 0; i < img.rgba.size(); ++i) {
    s = s * 1664525u + 1013904223u;
    img.rgba[i] = (i % 4 == 3) ? 255 : static_cast<std::uint8_t>(s >> 24);
  }
  return img;
}

inline std::vector<char> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

}  // namespace pba::test
