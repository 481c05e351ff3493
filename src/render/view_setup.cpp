#include "render/view_setup.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_access.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

namespace pba {

Bounds frame_bounds(const SplatFrame& f) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  float max_r = 0;
  for (size_t i = 0; i < f.centers.size(); ++i) {
    const float r = std::max(glm::length(f.axis_u[i]), glm::length(f.axis_v[i]));
    max_r = std::max(max_r, r);
    lo = glm::min(lo, f.centers[i] - r);
    hi = glm::max(hi, f.centers[i] + r);
  }
  for (size_t i = 0; i < f.sphere_centers.size(); ++i) {
    lo = glm::min(lo, f.sphere_centers[i] - f.sphere_radii[i]);
    hi = glm::max(hi, f.sphere_centers[i] + f.sphere_radii[i]);
  }
  for (const glm::vec3& v : f.triangle_vertices) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  Bounds b;
  if (f.centers.empty() && f.sphere_centers.empty() && f.triangle_vertices.empty()) return b;
  b.empty = false;
  b.center = 0.5f * (lo + hi);
  b.radius = std::max(0.5f * glm::length(hi - lo), 1e-6f);
  b.lo = lo;
  b.hi = hi;
  b.max_splat_radius = max_r;
  return b;
}

View camera_view(const Camera& camera, const Bounds& bounds, int width, int height) {
  float near = 0.1f, far = 100.0f;
  if (!bounds.empty) {
    const float d = glm::length(bounds.center - camera.position);
    far = (d + bounds.radius) * 1.01f;
    near = std::max((d - bounds.radius) * 0.99f, far * 1e-4f);  // camera inside: 1e-4·far
  }
  View v;
  v.view = glm::lookAt(camera.position, camera.target, camera.up);
  v.proj = glm::perspective(glm::radians(camera.fov_y_degrees),
                            static_cast<float>(width) / static_cast<float>(height), near, far);
  v.ortho = false;
  v.viewport = glm::vec2(width, height);
  return v;
}

View light_view(const glm::vec3& direction, const Bounds& bounds, int size) {
  const glm::vec3 dir = glm::normalize(direction);
  const glm::vec3 up = std::abs(dir.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const float r = bounds.radius;
  View v;
  v.view = glm::lookAt(bounds.center - dir * (2 * r), bounds.center, up);
  v.proj = glm::ortho(-r, r, -r, r, r, 3 * r);
  v.ortho = true;
  v.viewport = glm::vec2(static_cast<float>(size));
  return v;
}

std::array<glm::vec4, 6> frustum_planes(const glm::mat4& p) {
  const glm::vec4 r0 = glm::row(p, 0), r1 = glm::row(p, 1), r2 = glm::row(p, 2),
                  r3 = glm::row(p, 3);
  std::array<glm::vec4, 6> planes = {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2};
  for (auto& q : planes) q /= glm::length(glm::vec3(q));
  return planes;
}

}  // namespace pba
