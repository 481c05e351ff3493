// Where on screen the shading pass needs which work. llvmpipe runs both sides of every branch
// in a fragment shader, so a pixel costs the full shading (two lights, four shadow-map taps,
// the ground ray) whatever it shows; only geometry (here: rectangles) skips pixels.
// The screen is split into tiles (tile_mask.h), each of which takes the first that applies:
// `shadowed` may show a splat, with shadows (the splats can shadow themselves), `lit` the
// same without shadows, `ground_shadowed` may show only the ground and may read a shadow-map
// texel that a splat wrote (the ground under the light's view of the splats), `ground` may
// show only the ground, unshadowed, `inner_ground` only the ground's inner disc, where its
// fade is exactly 1 (one colour), and `background` shows nothing. Each set of tiles, as
// disjoint rectangles, is drawn with a shade.frag variant that leaves out what cannot happen
// there, so the pixels are the same as with the full shader everywhere. All bounds are
// conservative (a few pixels of margin) and fall back to the whole screen when a bound cannot
// be projected.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "render/screen_area.h"
#include "render/splat_culling.h"
#include "render/view_setup.h"

namespace pba {

// With edge anti-aliasing, `shadowed_outline` and `lit_outline` take the splat tiles that may
// hold an outline of the splats (DrawnSplats::outline_tiles and the quads' box), drawn with the
// edge anti-aliasing variants; the other splat tiles are inside the splat surface's image, or
// show spheres and triangles only, where the blend changes nothing, and take the plain ones.
struct ShadingRegions {
  std::vector<PixelRect> shadowed_outline, lit_outline, shadowed, lit, ground_shadowed, ground,
      inner_ground, background;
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
  // The splats the light's view drew (the frame has no spheres or triangles): where they lie
  // in the map, tighter than the frame's box. Null: the box.
  const DrawnSplats* casters = nullptr;
};

// `bounds` = frame_bounds of the frame (the splats cover no pixel outside its projection,
// plus the prefilter radius `prefilter_px`). `drawn`, if given, is where the splats the camera
// draws lie (the frame has no spheres or triangles): their tiles, tighter than the box.
// `outlines`, given with edge anti-aliasing, is where those splats lie whatever else the frame
// holds.
ShadingRegions shading_regions(const View& camera, const Bounds& bounds, float prefilter_px,
                               const GroundDisc& ground, const ShadowFootprint& shadow,
                               const DrawnSplats* drawn = nullptr,
                               const DrawnSplats* outlines = nullptr);

}  // namespace pba
