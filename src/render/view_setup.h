// The views a frame is drawn from: the camera (near/far fitted to the frame's bounds) and
// the orthographic shadow view of lights[0]. Plain glm math, no GL.
#pragma once

#include <array>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "render/camera.h"
#include "render/splat_frame.h"

namespace pba {

// Bounding sphere (of the bounding box) of everything that writes depth.
struct Bounds {
  glm::vec3 center{0};
  float radius = 0;
  bool empty = true;
  glm::vec3 lo{0}, hi{0};      // the box: splat centres ± their larger axis, spheres
  float max_splat_radius = 0;  // the largest axis (a splat with oblique axes pokes out a bit)
};
Bounds frame_bounds(const SplatFrame& frame);

struct View {
  glm::mat4 view{1}, proj{1};
  bool ortho = false;
  glm::vec2 viewport{1};
};

// Perspective view of `camera`; near and far enclose `bounds` (defaults when empty).
View camera_view(const Camera& camera, const Bounds& bounds, int width, int height);

// Orthographic view along `direction` (travel direction) that just encloses `bounds`.
View light_view(const glm::vec3& direction, const Bounds& bounds, int size);

// Eye-space frustum planes of a projection, normals inside and of unit length.
std::array<glm::vec4, 6> frustum_planes(const glm::mat4& proj);

}  // namespace pba
