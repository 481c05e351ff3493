#include "render/screen_area.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

namespace pba {

PixelRect hull(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect viewport_rect(const View& view) {
  return {0, 0, static_cast<int>(view.viewport.x), static_cast<int>(view.viewport.y)};
}

bool ScreenBox::add(const glm::vec3& world) {
  const glm::vec4 clip = view_.proj * view_.view * glm::vec4(world, 1.0f);
  if (!(clip.w > 1e-6f)) return ok_ = false;
  const glm::vec2 px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * view_.viewport;
  if (!std::isfinite(px.x) || !std::isfinite(px.y)) return ok_ = false;
  lo_ = glm::min(lo_, px);
  hi_ = glm::max(hi_, px);
  return true;
}

void ScreenBox::add_pixels(const glm::vec2& px) {
  lo_ = glm::min(lo_, px);
  hi_ = glm::max(hi_, px);
}

PixelRect ScreenBox::rect(float margin) const {
  const PixelRect all = viewport_rect(view_);
  if (!ok_) return all;
  if (lo_.x > hi_.x) return {};
  auto clamp_to = [](float v, int n) {
    return static_cast<int>(std::clamp(v, 0.0f, static_cast<float>(n)));
  };
  return {clamp_to(std::floor(lo_.x - margin), all.x1),
          clamp_to(std::floor(lo_.y - margin), all.y1), clamp_to(std::ceil(hi_.x + margin), all.x1),
          clamp_to(std::ceil(hi_.y + margin), all.y1)};
}

PixelRect box_rect(const View& view, const glm::vec3& lo, const glm::vec3& hi, float margin) {
  ScreenBox box(view);
  for (int k = 0; k < 8; ++k)
    box.add(glm::vec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z));
  return box.rect(margin);
}

PixelRect drawn_rect(const View& view, const DrawnSplats& drawn, float prefilter_px) {
  const float margin = drawn_margin_px(prefilter_px);
  PixelRect r;
  if (drawn.points_lo.x <= drawn.points_hi.x) {
    ScreenBox points(view);
    points.add_pixels(drawn.points_lo);
    points.add_pixels(drawn.points_hi);
    r = points.rect(margin);
  }
  if (drawn.quads_lo.x <= drawn.quads_hi.x)
    r = hull(r, box_rect(view, drawn.quads_lo, drawn.quads_hi, margin));
  return r;
}

void mark(TileMask& mask, const PixelRect& r) {
  if (r.empty()) return;
  mask.mark(glm::vec2(r.x0, r.y0), glm::vec2(r.x1 - 1, r.y1 - 1));
}

TileMask drawn_tiles(const View& view, const DrawnSplats& drawn, float prefilter_px) {
  TileMask tiles = drawn.point_tiles;
  if (drawn.quads_lo.x <= drawn.quads_hi.x)
    mark(tiles, box_rect(view, drawn.quads_lo, drawn.quads_hi, drawn_margin_px(prefilter_px)));
  return tiles;
}

}  // namespace pba
