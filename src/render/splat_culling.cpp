#include "render/splat_culling.h"

#include <glm/glm.hpp>

namespace pba {
namespace {

template <typename Facing>
void keep_if(const SplatFrame& f, Facing facing, SplatArrays& out) {
  out.centers.clear();
  out.axis_u.clear();
  out.axis_v.clear();
  out.colors.clear();
  for (size_t i = 0; i < f.centers.size(); ++i) {
    if (!facing(glm::cross(f.axis_u[i], f.axis_v[i]), f.centers[i])) continue;
    out.centers.push_back(f.centers[i]);
    out.axis_u.push_back(f.axis_u[i]);
    out.axis_v.push_back(f.axis_v[i]);
    out.colors.push_back(f.colors[i]);
  }
}

}  // namespace

void keep_front_facing_perspective(const SplatFrame& frame, const glm::vec3& eye,
                                   SplatArrays& out) {
  keep_if(
      frame, [&](const glm::vec3& n, const glm::vec3& c) { return glm::dot(n, eye - c) > 0; }, out);
}

void keep_front_facing_orthographic(const SplatFrame& frame, const glm::vec3& view_direction,
                                    SplatArrays& out) {
  keep_if(
      frame, [&](const glm::vec3& n, const glm::vec3&) { return glm::dot(n, view_direction) < 0; },
      out);
}

}  // namespace pba
