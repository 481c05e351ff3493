// Which splats cover one pixel of a splat frame, and what the renderer's passes make of each:
// a CPU copy of the footprint test (shaders/splat_footprint.frag.glsl) and of the visibility
// pass's push-back, for finding out why a single pixel looks as it does
// (render_quality_bench --probe, docs/render-quality.md). Not used to render.
#pragma once

#include <cstddef>
#include <glm/vec3.hpp>
#include <vector>

#include "render/splat_frame.h"
#include "render/view_setup.h"

namespace pba {

struct ProbedSplat {
  std::size_t index = 0;
  // Blended: within the push-back of the front surface, so it adds to the pixel's colour and
  // normal; hidden: behind it; clipped: its footprint holds the pixel but a clip line cuts it.
  enum class Role { Blended, Hidden, Clipped } role = Role::Hidden;
  float eye_depth = 0;    // where the pixel's ray meets the splat plane (eye space, < 0)
  float r = 0;            // |(s, t)| there (1: the ellipse's rim)
  float weight = 0;       // the attribute pass's Gaussian weight
  float reach = 0;        // edge anti-aliasing's coverage estimate c, 0 to 1.5
  float view_cosine = 0;  // between the normal and the direction to the eye
  float radius = 0;       // the longer axis, world units
  glm::vec3 normal{0};    // world space, unit
  bool has_clip_lines = false;
};

// The front-facing splats of `frame` whose footprint (the ellipse or the 1 px prefilter disc)
// holds the centre of pixel (x, y) of `view` (image rows top-down), in frame order.
std::vector<ProbedSplat> probe_pixel(const SplatFrame& frame, const View& view, int x, int y);

}  // namespace pba
