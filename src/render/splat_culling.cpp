#include "render/splat_culling.h"

#include <algorithm>
#include <glm/glm.hpp>

namespace pba {

void SplatArrays::clear() {
  centers.clear();
  axis_u.clear();
  axis_v.clear();
  colors.clear();
  clips.clear();
}

void SplatArrays::push_back(const SplatFrame& f, size_t i) {
  centers.push_back(f.centers[i]);
  axis_u.push_back(f.axis_u[i]);
  axis_v.push_back(f.axis_v[i]);
  colors.push_back(f.colors[i]);
  if (!f.clips.empty()) clips.push_back(f.clips[i]);
}

namespace {

// True if splat i is drawn as a point: its estimated image radius (generous for off-axis
// stretch) is at most kMaxPointRadiusPx, its centre lies in front of the eye, and its point
// lies inside the image (GL drops a point whose centre is clipped, even if part of it shows).
bool is_point(const SplatFrame& f, size_t i, const View& view, float prefilter_px) {
  const glm::vec4 c = view.view * glm::vec4(f.centers[i], 1.0f);
  const float r = std::max(glm::length(f.axis_u[i]), glm::length(f.axis_v[i]));
  const float depth = view.ortho ? 1.0f : -c.z;
  if (!(depth > 4 * r)) return false;  // close to the eye: perspective is far from affine
  const float px_per_unit = 0.5f * view.viewport.y * view.proj[1][1] / depth;
  const float radius_px = 1.5f * r * px_per_unit + 1.5f * prefilter_px + 2.0f;
  if (radius_px > kMaxPointRadiusPx) return false;
  const glm::vec4 clip = view.proj * c;
  const glm::vec2 px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * view.viewport;
  return px.x >= radius_px && px.y >= radius_px && px.x <= view.viewport.x - radius_px &&
         px.y <= view.viewport.y - radius_px;
}

template <typename Facing>
void select_if(const SplatFrame& f, size_t begin, size_t end, Facing facing, const View& view,
               float prefilter_px, SplatSelection& out) {
  out.points.clear();
  out.quads.clear();
  for (size_t i = begin; i < end; ++i) {
    if (!facing(glm::cross(f.axis_u[i], f.axis_v[i]), f.centers[i])) continue;
    (is_point(f, i, view, prefilter_px) ? out.points : out.quads).push_back(f, i);
  }
}

}  // namespace

void select_front_facing_perspective(const SplatFrame& frame, size_t begin, size_t end,
                                     const glm::vec3& eye, const View& view, float prefilter_px,
                                     SplatSelection& out) {
  select_if(
      frame, begin, end,
      [&](const glm::vec3& n, const glm::vec3& c) { return glm::dot(n, eye - c) > 0; }, view,
      prefilter_px, out);
}

void select_front_facing_orthographic(const SplatFrame& frame, size_t begin, size_t end,
                                      const glm::vec3& view_direction, const View& view,
                                      float prefilter_px, SplatSelection& out) {
  select_if(
      frame, begin, end,
      [&](const glm::vec3& n, const glm::vec3&) { return glm::dot(n, view_direction) < 0; }, view,
      prefilter_px, out);
}

}  // namespace pba
