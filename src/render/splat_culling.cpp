#include "render/splat_culling.h"

#include <algorithm>
#include <glm/glm.hpp>

namespace pba {

void DrawnSplats::reset(const View& view) {
  points_lo = glm::vec2(1e30f);
  points_hi = glm::vec2(-1e30f);
  quads_lo = glm::vec3(1e30f);
  quads_hi = glm::vec3(-1e30f);
  point_tiles.reset(static_cast<int>(view.viewport.x), static_cast<int>(view.viewport.y));
  outline_tiles.reset(static_cast<int>(view.viewport.x), static_cast<int>(view.viewport.y));
}

void DrawnSplats::merge(const DrawnSplats& o) {
  points_lo = glm::min(points_lo, o.points_lo);
  points_hi = glm::max(points_hi, o.points_hi);
  point_tiles.merge(o.point_tiles);
  outline_tiles.merge(o.outline_tiles);
  quads_lo = glm::min(quads_lo, o.quads_lo);
  quads_hi = glm::max(quads_hi, o.quads_hi);
}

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

// Per view: the lengths of the projection's rows 0, 1 and 3 (x, y, w) over eye-space xyz.
struct ProjectionRows {
  float x, y, w;
  explicit ProjectionRows(const glm::mat4& p)
      : x(glm::length(glm::vec3(p[0][0], p[1][0], p[2][0]))),
        y(glm::length(glm::vec3(p[0][1], p[1][1], p[2][1]))),
        w(glm::length(glm::vec3(p[0][3], p[1][3], p[2][3]))) {}
};

// How splat i is drawn: `point` if its estimated image radius (generous for off-axis stretch)
// is at most kMaxPointRadiusPx, its centre lies in front of the eye, and its point lies inside
// the image (GL drops a point whose centre is clipped, even if part of it shows). Then `px` is
// its centre's window position and `half_px` at least half the side of the square
// splat_point.vert.glsl draws: the rows of its Jacobian J, d(px)/d(eye) · (u, v), are no
// longer than |d(px)/d(eye)| · √(|u|² + |v|²), and d(px.x)/d(eye) = (W/2)(P₀ − ndc.x P₃)/w.
// `square` says px and half_px are set, for a quad too where the view is orthographic (its
// image is then exactly affine: within the same square, plus its prefilter stretch).
struct Shape {
  bool point = false, square = false;
  float radius = 0;  // the longer axis, world units
  glm::vec2 px{0};
  float half_px = 0;
};

Shape shape(const SplatFrame& f, size_t i, const View& view, const ProjectionRows& rows,
            float prefilter_px) {
  Shape out;
  const glm::vec4 c = view.view * glm::vec4(f.centers[i], 1.0f);
  const float r = std::max(glm::length(f.axis_u[i]), glm::length(f.axis_v[i]));
  out.radius = r;
  const float depth = view.ortho ? 1.0f : -c.z;
  if (!(depth > 4 * r)) return out;  // close to the eye: perspective is far from affine
  const float px_per_unit = 0.5f * view.viewport.y * view.proj[1][1] / depth;
  const float radius_px = 1.5f * r * px_per_unit + 1.5f * prefilter_px + 2.0f;
  if (radius_px > kMaxPointRadiusPx && !view.ortho) return out;
  const glm::vec4 clip = view.proj * c;
  const glm::vec2 ndc = glm::vec2(clip) / clip.w;
  out.px = (ndc * 0.5f + 0.5f) * view.viewport;
  out.point = radius_px <= kMaxPointRadiusPx && out.px.x >= radius_px && out.px.y >= radius_px &&
              out.px.x <= view.viewport.x - radius_px && out.px.y <= view.viewport.y - radius_px;
  out.square = out.point || view.ortho;
  const float gain = std::max(view.viewport.x * (rows.x + std::abs(ndc.x) * rows.w),
                              view.viewport.y * (rows.y + std::abs(ndc.y) * rows.w));
  out.half_px = std::max(0.5f * gain / clip.w * std::sqrt(2.0f) * r, prefilter_px) + 0.05f;
  return out;
}

// Whether splat i, with normal n (unnormalized) and facing = n · to_viewer > 0, may hold an
// outline of the surface (kOutlineCosine).
bool may_hold_outline(const SplatFrame& f, size_t i, const glm::vec3& n, float facing,
                      const glm::vec3& to_viewer) {
  if (!f.clips.empty() && (f.clips[i].a != glm::vec3(0.0f) || f.clips[i].b != glm::vec3(0.0f)))
    return true;
  return facing * facing <
         kOutlineCosine * kOutlineCosine * glm::dot(n, n) * glm::dot(to_viewer, to_viewer);
}

// `to_viewer(c)`: the direction from a splat centre c towards the viewer.
template <typename ToViewer>
void select_if(const SplatFrame& f, size_t begin, size_t end, ToViewer to_viewer, const View& view,
               float prefilter_px, SplatSelection& out) {
  out.points.clear();
  out.quads.clear();
  DrawnSplats& d = out.drawn;
  d.reset(view);
  const float margin = drawn_margin_px(prefilter_px);
  const ProjectionRows rows(view.proj);
  for (size_t i = begin; i < end; ++i) {
    const glm::vec3 n = glm::cross(f.axis_u[i], f.axis_v[i]), to_eye = to_viewer(f.centers[i]);
    const float facing = glm::dot(n, to_eye);
    if (!(facing > 0)) continue;
    const Shape s = shape(f, i, view, rows, prefilter_px);
    if (s.point)
      out.points.push_back(f, i);
    else
      out.quads.push_back(f, i);
    if (s.square) {
      d.points_lo = glm::min(d.points_lo, s.px - s.half_px);
      d.points_hi = glm::max(d.points_hi, s.px + s.half_px);
      d.point_tiles.mark(s.px - (s.half_px + margin), s.px + (s.half_px + margin));
      if (may_hold_outline(f, i, n, facing, to_eye))
        d.outline_tiles.mark(s.px - (s.half_px + margin), s.px + (s.half_px + margin));
    } else {
      d.quads_lo = glm::min(d.quads_lo, f.centers[i] - 1.5f * s.radius);
      d.quads_hi = glm::max(d.quads_hi, f.centers[i] + 1.5f * s.radius);
    }
  }
}

}  // namespace

void select_front_facing_perspective(const SplatFrame& frame, size_t begin, size_t end,
                                     const glm::vec3& eye, const View& view, float prefilter_px,
                                     SplatSelection& out) {
  select_if(
      frame, begin, end, [&](const glm::vec3& c) { return eye - c; }, view, prefilter_px, out);
}

void select_front_facing_orthographic(const SplatFrame& frame, size_t begin, size_t end,
                                      const glm::vec3& view_direction, const View& view,
                                      float prefilter_px, SplatSelection& out) {
  select_if(
      frame, begin, end, [&](const glm::vec3&) { return -view_direction; }, view, prefilter_px,
      out);
}

}  // namespace pba
