#include "render/splat_probe.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "render/splat_constants.h"

namespace pba {
namespace {

constexpr float kGaussian = 1 / (2 * kGaussianSigma2);  // the weight is exp(-kGaussian r²)

// The splat plane (c, u, v, normal n) in eye space, met by rays from the eye.
struct EyeSplat {
  glm::vec3 c, u, v, n;
  // (s, t) where the ray through eye-space direction `ray` meets the plane, and that point.
  glm::vec2 st(const glm::vec3& ray, glm::vec3* at = nullptr) const {
    const glm::vec3 p = ray * (glm::dot(n, c) / glm::dot(n, ray)), d = p - c;
    if (at) *at = p;
    const float uu = glm::dot(u, u), uv = glm::dot(u, v), vv = glm::dot(v, v);
    const float du = glm::dot(u, d), dv = glm::dot(v, d), det = uu * vv - uv * uv;
    return {(vv * du - uv * dv) / det, (uu * dv - uv * du) / det};
  }
};

// The eye-space ray through window position `win` (pixels, y up).
glm::vec3 ray_through(const View& view, const glm::vec2& win) {
  const glm::vec2 ndc = win / view.viewport * 2.0f - 1.0f;
  const glm::vec4 near_point = glm::inverse(view.proj) * glm::vec4(ndc, -1, 1);
  return glm::vec3(near_point) / near_point.w;
}

}  // namespace

std::vector<ProbedSplat> probe_pixel(const SplatFrame& f, const View& view, int x, int y) {
  const glm::vec2 win(static_cast<float>(x) + 0.5f, view.viewport.y - static_cast<float>(y) - 0.5f);
  const glm::vec3 ray = ray_through(view, win);
  const glm::vec3 ray_x = ray_through(view, win + glm::vec2(1, 0)),
                  ray_y = ray_through(view, win + glm::vec2(0, 1));
  const glm::mat3 linear(view.view);
  std::vector<ProbedSplat> out;
  float front = -1e30f;  // the nearest pushed-back depth of an unclipped footprint
  for (std::size_t i = 0; i < f.centers.size(); ++i) {
    const glm::vec3 c(view.view * glm::vec4(f.centers[i], 1));
    EyeSplat s{c, linear * f.axis_u[i], linear * f.axis_v[i], {}};
    s.n = glm::cross(s.u, s.v);
    const glm::vec3 to_eye = view.ortho ? glm::vec3(0, 0, 1) : -c;
    if (!(glm::dot(s.n, to_eye) > 0) || !(glm::dot(s.n, ray) < 0)) continue;
    glm::vec3 p;
    const glm::vec2 st = s.st(ray, &p);
    const glm::vec4 clip = view.proj * glm::vec4(c, 1);
    const glm::vec2 center_px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * view.viewport;
    const float to_center = glm::length(win - center_px);
    const float r2 =
        std::min(glm::dot(st, st), to_center * to_center / (kPrefilterPx * kPrefilterPx));
    if (r2 > 1) continue;
    ProbedSplat probe;
    probe.index = i;
    probe.eye_depth = p.z;
    probe.r = glm::length(st);
    probe.weight = std::exp(-kGaussian * r2);
    probe.view_cosine = glm::dot(glm::normalize(s.n), glm::normalize(-p));
    probe.radius = std::max(glm::length(f.axis_u[i]), glm::length(f.axis_v[i]));
    probe.normal = glm::normalize(glm::cross(f.axis_u[i], f.axis_v[i]));
    // Reach as pixel_coverage computes it, with d(s, t)/dx and /dy from the neighbouring rays.
    const glm::vec2 jx = s.st(ray_x) - st, jy = s.st(ray_y) - st;
    const float slope =
        glm::length(glm::vec2(glm::dot(st, jx), glm::dot(st, jy))) / std::max(probe.r, 1e-6f);
    float inside_px =
        std::max((1 - probe.r) / std::max(slope, 1e-6f), 0.5f * (kPrefilterPx - to_center));
    bool clipped = false;
    if (!f.clips.empty())
      for (const glm::vec3& line : {f.clips[i].a, f.clips[i].b}) {
        if (line == glm::vec3(0)) continue;
        probe.has_clip_lines = true;
        const glm::vec2 ab(line);
        clipped = clipped || glm::dot(ab, st) > line.z;
        const float line_slope = glm::length(glm::vec2(glm::dot(ab, jx), glm::dot(ab, jy)));
        if (line_slope > 0)
          inside_px = std::min(inside_px, (line.z - glm::dot(ab, st)) / line_slope);
      }
    probe.reach = std::clamp(0.5f + inside_px, 0.0f, 1.5f);
    // The visibility pass pushes the splat back along the rays by kDepthOffset radii.
    const float push = kDepthOffset * std::max(glm::length(s.u), glm::length(s.v));
    const float depth = view.ortho ? p.z - push : p.z * (1 + push / glm::length(c));
    probe.role = clipped ? ProbedSplat::Role::Clipped : ProbedSplat::Role::Hidden;
    if (!clipped) front = std::max(front, depth);
    out.push_back(probe);
  }
  // The attribute pass keeps the fragments no farther than the front surface's pushed depth.
  for (ProbedSplat& probe : out)
    if (probe.role != ProbedSplat::Role::Clipped && probe.eye_depth >= front)
      probe.role = ProbedSplat::Role::Blended;
  return out;
}

}  // namespace pba
