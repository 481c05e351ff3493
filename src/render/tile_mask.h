// Which kTilePx × kTilePx tiles of a viewport something covers: a coarse picture of where a
// view's splats (or their shadow) lie, fine enough to skip the empty parts of a bounding box.
#pragma once

#include <algorithm>
#include <cstdint>
#include <glm/vec2.hpp>
#include <vector>

#include "util/error.h"

namespace pba {

constexpr int kTileShift = 4;
constexpr int kTilePx = 1 << kTileShift;

class TileMask {
 public:
  // No tile set, over a viewport of `width` × `height` pixels.
  void reset(int width, int height) {
    cols_ = (width + kTilePx - 1) >> kTileShift;
    rows_ = (height + kTilePx - 1) >> kTileShift;
    set_.assign(static_cast<size_t>(cols_) * rows_, 0);
  }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  bool at(int col, int row) const { return set_[static_cast<size_t>(row) * cols_ + col] != 0; }

  // Sets every tile that the pixels [lo, hi] touch (window coordinates, clipped to the
  // viewport).
  void mark(const glm::vec2& lo, const glm::vec2& hi) {
    if (!(lo.x <= hi.x && lo.y <= hi.y) || cols_ == 0) return;
    const int c0 = tile_of(lo.x, cols_), c1 = tile_of(hi.x, cols_);
    const int r0 = tile_of(lo.y, rows_), r1 = tile_of(hi.y, rows_);
    for (int r = r0; r <= r1; ++r)
      std::fill(set_.begin() + static_cast<long>(r) * cols_ + c0,
                set_.begin() + static_cast<long>(r) * cols_ + c1 + 1, std::uint8_t{1});
  }

  // Sets the tiles `other` (over the same viewport) has set.
  void merge(const TileMask& other) {
    PBA_CHECK_EQ(other.set_.size(), set_.size());
    for (size_t k = 0; k < set_.size(); ++k) set_[k] |= other.set_[k];
  }

 private:
  static int tile_of(float px, int n) {
    const float clamped = std::clamp(px, 0.0f, static_cast<float>(n << kTileShift) - 1.0f);
    return static_cast<int>(clamped) >> kTileShift;
  }
  int cols_ = 0, rows_ = 0;
  std::vector<std::uint8_t> set_;
};

}  // namespace pba
