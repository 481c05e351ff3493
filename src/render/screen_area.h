// Areas of a view's pixels: rectangles, and the conservative screen rectangle (or tiles) of
// world points or of the splats a view drew. Used to clear only what a frame wrote
// (splat_renderer.cpp) and to split the shading pass into regions (shading_regions.h). Plain glm
// math, no GL.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "render/splat_culling.h"
#include "render/view_setup.h"

namespace pba {

// Pixel rectangle [x0, x1) × [y0, y1) in window coordinates (y up, as gl_FragCoord).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long area() const { return empty() ? 0 : static_cast<long>(x1 - x0) * (y1 - y0); }
  bool operator==(const PixelRect& o) const {
    return x0 == o.x0 && y0 == o.y0 && x1 == o.x1 && y1 == o.y1;
  }
};

// The smallest rectangle holding both (an empty one is ignored).
PixelRect hull(const PixelRect& a, const PixelRect& b);

// The whole viewport of `view`.
PixelRect viewport_rect(const View& view);

// Screen bounding rectangle of world points, or the whole viewport if one of them is not in
// front of the eye (its image is then unbounded).
class ScreenBox {
 public:
  explicit ScreenBox(const View& v) : view_(v) {}
  bool add(const glm::vec3& world);
  void add_pixels(const glm::vec2& px);
  // The rectangle grown by `margin` pixels, clipped to the viewport; all of it if unbounded.
  PixelRect rect(float margin) const;

 private:
  const View& view_;
  glm::vec2 lo_{1e30f}, hi_{-1e30f};
  bool ok_ = true;
};

// The box [lo, hi]'s image, grown by `margin` pixels.
PixelRect box_rect(const View& view, const glm::vec3& lo, const glm::vec3& hi, float margin);

// Every pixel the splats of `drawn` (culled for `view`) can cover, with drawn_margin_px to
// spare; empty if none.
PixelRect drawn_rect(const View& view, const DrawnSplats& drawn, float prefilter_px);

// The tiles of `mask` that `r` touches are set.
void mark(TileMask& mask, const PixelRect& r);

// The tiles those pixels touch: the points' tiles and the quads' box.
TileMask drawn_tiles(const View& view, const DrawnSplats& drawn, float prefilter_px);

}  // namespace pba
