// Where on screen the shading pass needs which work. llvmpipe runs both sides of every branch
// in a fragment shader, so a pixel costs the full shading (two lights, four shadow-map taps,
// the ground ray) whatever it shows; only geometry (here: scissor rectangles) skips pixels.
// The screen is split into four disjoint sets of pixel rectangles: `shadowed` may read a
// shadow-map texel that a splat wrote (splats, and the ground under the light's view of them),
// `lit` may show a splat but reads no such texel (only without shadows), `ground` may show
// only the ground, unshadowed, and `background` shows nothing. Each is drawn with a
// shade.frag variant that leaves out what cannot happen there, so the pixels are the same as
// with the full shader everywhere. All rectangles are conservative (a few pixels of
// margin) and fall back to the whole screen when a bound cannot be projected.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "render/splat_culling.h"
#include "render/view_setup.h"

namespace pba {

// Pixel rectangle [x0, x1) × [y0, y1) in window coordinates (y up, as gl_FragCoord).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

struct ShadingRegions {
  std::vector<PixelRect> shadowed, lit, ground, background;
};

struct GroundDisc {
  bool enabled = false;
  glm::vec3 point{0}, normal{0, 1, 0};  // world space, normal unit
  glm::vec3 center{0};                  // the disc's centre, on the plane
  float radius = 0;                     // nothing of the ground shows beyond it
};

struct ShadowFootprint {
  bool enabled = false;
  View light;               // the shadow map's orthographic view
  float normal_offset = 0;  // receivers are tested at p + n · offset (world units)
  float texel = 0;          // one shadow-map texel, world units
};

// `bounds` = frame_bounds of the frame (the splats cover no pixel outside its projection,
// plus the prefilter radius `prefilter_px`). `drawn`, if given, is where the splats the camera
// draws lie (the frame has no spheres or triangles): their pixels, tighter than the box.
ShadingRegions shading_regions(const View& camera, const Bounds& bounds, float prefilter_px,
                               const GroundDisc& ground, const ShadowFootprint& shadow,
                               const DrawnSplats* drawn = nullptr);

// `outer` minus `inner` as at most four disjoint rectangles (`inner` clipped to `outer`).
std::vector<PixelRect> subtract(const PixelRect& outer, const PixelRect& inner);

}  // namespace pba
