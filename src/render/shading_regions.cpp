#include "render/shading_regions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>

namespace pba {
namespace {

// Two unit vectors spanning the plane with unit normal n.
void plane_axes(const glm::vec3& n, glm::vec3& e1, glm::vec3& e2) {
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  e1 = glm::normalize(glm::cross(helper, n));
  e2 = glm::cross(n, e1);
}

// What a tile of the screen may show, in the order a tile takes the first that applies:
// splats, nothing but the background, the ground with a shadow, the ground's inner disc, the
// ground.
enum TileClass : std::uint8_t {
  kBackground,
  kInnerGround,
  kGround,
  kGroundShadowed,
  kSplats,
  kSplatOutline
};

// What the ground can show in a tile.
enum class GroundShows : std::uint8_t {
  kNothing,  // every pixel's ray misses the plane, or meets it where the fade is 0
  kInner,    // every pixel's ray meets the plane where the fade is exactly 1
  kAny
};

// Distance from the origin to the convex quadrilateral q[0..3] (in order round it).
double distance_to_quad(const std::array<glm::dvec2, 4>& q) {
  double side = 0, nearest = 1e300;
  bool inside = true;
  for (int k = 0; k < 4; ++k) {
    const glm::dvec2 a = q[k], b = q[(k + 1) % 4], ab = b - a;
    const double cross = ab.x * -a.y - ab.y * -a.x;  // which side of a→b the origin is
    if (k == 0) side = cross;
    inside = inside && cross * side > 0;
    const double t = std::clamp(glm::dot(-a, ab) / std::max(glm::dot(ab, ab), 1e-300), 0.0, 1.0);
    nearest = std::min(nearest, glm::length(a + t * ab));
  }
  return inside ? 0.0 : nearest;
}

// What the ground shows in each tile (row by row), as shade.frag decides it per pixel: the
// ray through the pixel centre meets the plane if it faces it, at a distance d from the disc's
// centre, and fades as 1 − smoothstep(R/2, R, d). The ray's facing is affine in the pixel's
// position, so if the four corners of a tile face the plane so do all its pixels, and their
// points on the plane lie in the convex quadrilateral of the corners' points: within R/2 of
// the centre if those are, beyond R if it is. Margins cover the float rounding on the GPU.
std::vector<GroundShows> ground_in_tiles(const View& camera, const GroundDisc& ground, int cols,
                                         int rows, const PixelRect& screen) {
  const glm::dmat4 inv_proj = glm::inverse(glm::dmat4(camera.proj));
  const glm::dmat4 inv_view = glm::inverse(glm::dmat4(camera.view));
  const glm::dvec3 eye(inv_view[3]), n(ground.normal), center(ground.center);
  glm::vec3 e1f, e2f;
  plane_axes(ground.normal, e1f, e2f);
  const glm::dvec3 e1(e1f), e2(e2f);
  const double radius = ground.radius;
  const double margin = 1e-3 * radius + 1e-4 * glm::length(center - eye);
  // Per corner of the tile grid: the facing's sign (-1 meets the plane, +1 misses, 0 too
  // close to tell) and the point on the plane, in (e1, e2) about the centre.
  const int w = cols + 1;
  std::vector<int> facing(static_cast<size_t>(w) * (rows + 1));
  std::vector<glm::dvec2> on_plane(facing.size());
  for (int r = 0; r <= rows; ++r)
    for (int c = 0; c <= cols; ++c) {
      const glm::dvec2 px(std::min(c * kTilePx, screen.x1), std::min(r * kTilePx, screen.y1));
      const glm::dvec4 near =
          inv_proj * glm::dvec4(px / glm::dvec2(camera.viewport) * 2.0 - 1.0, -1.0, 1.0);
      const glm::dvec3 dir = glm::dvec3(inv_view * glm::dvec4(glm::dvec3(near) / near.w, 0.0));
      const double f = glm::dot(n, dir) / glm::length(dir);
      const size_t k = static_cast<size_t>(r) * w + c;
      facing[k] = f < -1e-4 ? -1 : f > 1e-4 ? 1 : 0;
      if (facing[k] < 0) {
        const glm::dvec3 g = eye + dir * (glm::dot(center - eye, n) / glm::dot(dir, n)) - center;
        on_plane[k] = {glm::dot(g, e1), glm::dot(g, e2)};
      }
    }
  std::vector<GroundShows> out(static_cast<size_t>(cols) * rows, GroundShows::kAny);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::array<size_t, 4> k = {
          static_cast<size_t>(r) * w + c, static_cast<size_t>(r) * w + c + 1,
          static_cast<size_t>(r + 1) * w + c + 1, static_cast<size_t>(r + 1) * w + c};
      int meets = 0, misses = 0;
      for (size_t j : k) meets += facing[j]<0, misses += facing[j]> 0;
      GroundShows& shows = out[static_cast<size_t>(r) * cols + c];
      if (misses == 4) shows = GroundShows::kNothing;
      if (meets != 4) continue;
      const std::array<glm::dvec2, 4> q = {on_plane[k[0]], on_plane[k[1]], on_plane[k[2]],
                                           on_plane[k[3]]};
      double farthest = 0;
      for (const glm::dvec2& p : q) farthest = std::max(farthest, glm::length(p));
      if (farthest < 0.5 * radius - margin) shows = GroundShows::kInner;
      if (distance_to_quad(q) > radius + margin) shows = GroundShows::kNothing;
    }
  return out;
}

// The tiles of class `c` as disjoint rectangles clipped to `screen`: runs along each row, a
// run merged into the rectangle above it when that spans the same columns.
std::vector<PixelRect> rects_of(const std::vector<std::uint8_t>& classes, int cols, int rows,
                                std::uint8_t c, const PixelRect& screen) {
  std::vector<PixelRect> out;
  std::vector<size_t> above, here;  // rectangles ending at the row below / this row
  for (int r = 0; r < rows; ++r) {
    here.clear();
    for (int c0 = 0; c0 < cols;) {
      if (classes[static_cast<size_t>(r) * cols + c0] != c) {
        ++c0;
        continue;
      }
      int c1 = c0 + 1;
      while (c1 < cols && classes[static_cast<size_t>(r) * cols + c1] == c) ++c1;
      const PixelRect run{c0 * kTilePx, r * kTilePx, std::min(c1 * kTilePx, screen.x1),
                          std::min((r + 1) * kTilePx, screen.y1)};
      size_t k = 0;
      while (k < above.size() && !(out[above[k]].x0 == run.x0 && out[above[k]].x1 == run.x1)) ++k;
      if (k < above.size()) {
        out[above[k]].y1 = run.y1;
        here.push_back(above[k]);
      } else {
        here.push_back(out.size());
        out.push_back(run);
      }
      c0 = c1;
    }
    std::swap(above, here);
  }
  return out;
}

// The ground points whose shadow test (at p + n · offset) reads the light-space rectangle
// [lo, hi] (light eye coordinates across the light): its four edges along the light meet the
// raised ground in a parallelogram, whose screen rectangle this is.
PixelRect ground_under(const View& camera, const GroundDisc& ground, const ShadowFootprint& shadow,
                       const glm::vec2& lo, const glm::vec2& hi) {
  const glm::mat4 light_to_world = glm::inverse(shadow.light.view);
  const glm::vec3 dir = glm::normalize(glm::vec3(light_to_world * glm::vec4(0, 0, -1, 0)));
  const float along = glm::dot(dir, ground.normal);
  const glm::vec3 raised = ground.point + ground.normal * shadow.normal_offset;
  ScreenBox box(camera);
  if (std::abs(along) < 1e-4f) box.add(glm::vec3(NAN));  // grazing light: unbounded
  for (int k = 0; k < 4; ++k) {
    const glm::vec3 edge =
        glm::vec3(light_to_world * glm::vec4(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, 0, 1));
    const float t = glm::dot(raised - edge, ground.normal) / along;
    box.add(edge + t * dir - ground.normal * shadow.normal_offset);
  }
  return box.rect(kMarginPx);
}

// Marks in `tiles` the ground whose shadow test can read a texel that a caster wrote: under
// each tile of the light's view of the casters (their box if `shadow.casters` is null), grown
// by the taps' reach (one texel each way, plus the 2×2 filter) and a texel of rounding.
// Elsewhere every tap reads the cleared depth 1 and the full shader's visibility is exactly 1.
void mark_ground_shadow(TileMask& tiles, const View& camera, const Bounds& bounds,
                        float prefilter_px, const GroundDisc& ground,
                        const ShadowFootprint& shadow) {
  const glm::vec2 reach(4.0f * shadow.texel);
  if (!shadow.casters) {
    const glm::vec3 lo = bounds.lo - 0.5f * bounds.max_splat_radius,
                    hi = bounds.hi + 0.5f * bounds.max_splat_radius;
    glm::vec2 light_lo(1e30f), light_hi(-1e30f);
    for (int k = 0; k < 8; ++k) {
      const glm::vec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
      const glm::vec2 q(shadow.light.view * glm::vec4(corner, 1.0f));
      light_lo = glm::min(light_lo, q);
      light_hi = glm::max(light_hi, q);
    }
    mark(tiles, ground_under(camera, ground, shadow, light_lo - reach, light_hi + reach));
    return;
  }
  // Shadow-map pixels to light eye coordinates (the projection is orthographic).
  const glm::mat4 unproject = glm::inverse(shadow.light.proj);
  auto light_eye = [&](int px, int py) {
    const glm::vec2 ndc = glm::vec2(px, py) / shadow.light.viewport * 2.0f - 1.0f;
    return glm::vec2(unproject * glm::vec4(ndc, 0, 1));
  };
  const TileMask casters = drawn_tiles(shadow.light, *shadow.casters, prefilter_px);
  for (int r = 0; r < casters.rows(); ++r)
    for (int c = 0; c < casters.cols(); ++c) {
      if (!casters.at(c, r)) continue;
      const glm::vec2 a = light_eye(c * kTilePx, r * kTilePx),
                      b = light_eye((c + 1) * kTilePx, (r + 1) * kTilePx);
      mark(tiles,
           ground_under(camera, ground, shadow, glm::min(a, b) - reach, glm::max(a, b) + reach));
    }
}

}  // namespace

ShadingRegions shading_regions(const View& camera, const Bounds& bounds, float prefilter_px,
                               const GroundDisc& ground, const ShadowFootprint& shadow,
                               const DrawnSplats* drawn, const DrawnSplats* outlines) {
  const PixelRect screen = viewport_rect(camera);
  // Splats: the tiles of the points' squares and of the quads' box. Without `drawn`, the
  // bounding box, grown by half the largest radius (c + s·u + t·v with s² + t² ≤ 1 lies
  // within √2 of the larger axis from c, whatever the angle between u and v).
  TileMask splats;
  if (drawn) {
    splats = drawn_tiles(camera, *drawn, prefilter_px);
  } else {
    splats.reset(screen.x1, screen.y1);
    if (!bounds.empty)
      mark(splats,
           box_rect(camera, bounds.lo - 0.5f * bounds.max_splat_radius,
                    bounds.hi + 0.5f * bounds.max_splat_radius, drawn_margin_px(prefilter_px)));
  }
  // Edge anti-aliasing: the points' outline tiles and the quads' box.
  TileMask outline;
  outline.reset(screen.x1, screen.y1);
  if (outlines) {
    outline.merge(outlines->outline_tiles);
    if (outlines->quads_lo.x <= outlines->quads_hi.x)
      mark(outline,
           box_rect(camera, outlines->quads_lo, outlines->quads_hi, drawn_margin_px(prefilter_px)));
  }
  // Ground: the square around the disc.
  TileMask ground_tiles;
  ground_tiles.reset(screen.x1, screen.y1);
  if (ground.enabled) {
    glm::vec3 e1, e2;
    plane_axes(ground.normal, e1, e2);
    ScreenBox box(camera);
    for (int k = 0; k < 4; ++k)
      box.add(ground.center +
              ground.radius * ((k & 1 ? 1.0f : -1.0f) * e1 + (k & 2 ? 1.0f : -1.0f) * e2));
    mark(ground_tiles, box.rect(kMarginPx));
  }
  // Shadow-map reads that can find a caster: the splats (their own tiles), and the ground
  // under the light's view of them.
  const bool shadows = shadow.enabled && !bounds.empty;
  TileMask shadow_tiles;
  shadow_tiles.reset(screen.x1, screen.y1);
  if (shadows && ground.enabled)
    mark_ground_shadow(shadow_tiles, camera, bounds, prefilter_px, ground, shadow);

  const int cols = splats.cols(), rows = splats.rows();
  const std::vector<GroundShows> shows =
      ground.enabled ? ground_in_tiles(camera, ground, cols, rows, screen)
                     : std::vector<GroundShows>(static_cast<size_t>(cols) * rows);
  std::vector<std::uint8_t> classes(static_cast<size_t>(cols) * rows, kBackground);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const GroundShows g = shows[static_cast<size_t>(r) * cols + c];
      classes[static_cast<size_t>(r) * cols + c] =
          splats.at(c, r) && outline.at(c, r)                    ? kSplatOutline
          : splats.at(c, r)                                      ? kSplats
          : !ground_tiles.at(c, r) || g == GroundShows::kNothing ? kBackground
          : shadow_tiles.at(c, r)                                ? kGroundShadowed
          : g == GroundShows::kInner                             ? kInnerGround
                                                                 : kGround;
    }
  ShadingRegions out;
  (shadows ? out.shadowed_outline : out.lit_outline) =
      rects_of(classes, cols, rows, kSplatOutline, screen);
  (shadows ? out.shadowed : out.lit) = rects_of(classes, cols, rows, kSplats, screen);
  out.ground_shadowed = rects_of(classes, cols, rows, kGroundShadowed, screen);
  out.ground = rects_of(classes, cols, rows, kGround, screen);
  out.inner_ground = rects_of(classes, cols, rows, kInnerGround, screen);
  out.background = rects_of(classes, cols, rows, kBackground, screen);
  return out;
}

}  // namespace pba
