// Back-face culling of splats on the CPU, before upload. llvmpipe's vertex stage runs in
// one thread at a fixed cost per vertex, culled or not, so dropping the half of a closed
// surface that faces away (one dot product per splat) saves that half of the vertex work.
// The vertex shader still culls too; order is kept, so results stay deterministic.
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "render/splat_frame.h"

namespace pba {

struct SplatArrays {
  std::vector<glm::vec3> centers, axis_u, axis_v, colors;
  size_t size() const { return centers.size(); }
};

// The splats of `frame` whose normal cross(u, v) faces the viewer, in their original order:
// a perspective eye at `eye`, or (orthographic) a viewer looking along `view_direction`.
void keep_front_facing_perspective(const SplatFrame& frame, const glm::vec3& eye, SplatArrays& out);
void keep_front_facing_orthographic(const SplatFrame& frame, const glm::vec3& view_direction,
                                    SplatArrays& out);

}  // namespace pba
