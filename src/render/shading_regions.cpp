#include "render/shading_regions.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <optional>

namespace pba {
namespace {

// Pixels of margin around every projected bound: float rounding of the projection and the
// affine (point) approximation of the splats' images stay far below it.
constexpr float kMarginPx = 3.0f;

// Screen bounding rectangle of world points, or nothing if one of them is not in front of
// the eye (its image is then unbounded).
class ScreenBox {
 public:
  explicit ScreenBox(const View& v) : view_(v) {}
  bool add(const glm::vec3& world) {
    const glm::vec4 clip = view_.proj * view_.view * glm::vec4(world, 1.0f);
    if (!(clip.w > 1e-6f)) return ok_ = false;
    const glm::vec2 px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * view_.viewport;
    if (!std::isfinite(px.x) || !std::isfinite(px.y)) return ok_ = false;
    lo_ = glm::min(lo_, px);
    hi_ = glm::max(hi_, px);
    return true;
  }
  void add_pixels(const glm::vec2& px) {
    lo_ = glm::min(lo_, px);
    hi_ = glm::max(hi_, px);
  }
  // The rectangle grown by `margin` pixels, clipped to the screen; the screen if unbounded.
  PixelRect rect(float margin) const {
    const int w = static_cast<int>(view_.viewport.x), h = static_cast<int>(view_.viewport.y);
    if (!ok_) return {0, 0, w, h};
    if (lo_.x > hi_.x) return {};
    auto clamp_to = [](float v, int n) {
      return static_cast<int>(std::clamp(v, 0.0f, static_cast<float>(n)));
    };
    return {clamp_to(std::floor(lo_.x - margin), w), clamp_to(std::floor(lo_.y - margin), h),
            clamp_to(std::ceil(hi_.x + margin), w), clamp_to(std::ceil(hi_.y + margin), h)};
  }

 private:
  const View& view_;
  glm::vec2 lo_{1e30f}, hi_{-1e30f};
  bool ok_ = true;
};

PixelRect hull(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect intersect(const PixelRect& a, const PixelRect& b) {
  PixelRect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
              std::min(a.y1, b.y1)};
  return r.empty() ? PixelRect{} : r;
}

// Two unit vectors spanning the plane with unit normal n.
void plane_axes(const glm::vec3& n, glm::vec3& e1, glm::vec3& e2) {
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  e1 = glm::normalize(glm::cross(helper, n));
  e2 = glm::cross(n, e1);
}

}  // namespace

std::vector<PixelRect> subtract(const PixelRect& outer, const PixelRect& inner_in) {
  const PixelRect inner = intersect(outer, inner_in);
  if (outer.empty()) return {};
  if (inner.empty()) return {outer};
  std::vector<PixelRect> out;
  auto keep = [&](PixelRect r) {
    if (!r.empty()) out.push_back(r);
  };
  keep({outer.x0, outer.y0, outer.x1, inner.y0});  // below
  keep({outer.x0, inner.y1, outer.x1, outer.y1});  // above
  keep({outer.x0, inner.y0, inner.x0, inner.y1});  // left
  keep({inner.x1, inner.y0, outer.x1, inner.y1});  // right
  return out;
}

ShadingRegions shading_regions(const View& camera, const Bounds& bounds, float prefilter_px,
                               const GroundDisc& ground, const ShadowFootprint& shadow,
                               const DrawnSplats* drawn) {
  const PixelRect screen{0, 0, static_cast<int>(camera.viewport.x),
                         static_cast<int>(camera.viewport.y)};
  // Splats: the bounding box, grown by half the largest radius (c + s·u + t·v with s² + t² ≤ 1
  // lies within √2 of the larger axis from c, whatever the angle between u and v).
  // With `drawn`: the points' squares, and the quads' box.
  auto box_rect = [&](const glm::vec3& lo, const glm::vec3& hi) {
    ScreenBox box(camera);
    for (int k = 0; k < 8; ++k)
      box.add(glm::vec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z));
    return box.rect(kMarginPx + prefilter_px + 2.0f);  // + the points' affine error
  };
  PixelRect splats;
  if (drawn) {
    if (drawn->points_lo.x <= drawn->points_hi.x) {
      ScreenBox points(camera);
      points.add_pixels(drawn->points_lo);
      points.add_pixels(drawn->points_hi);
      splats = points.rect(kMarginPx + prefilter_px + 2.0f);
    }
    if (drawn->quads_lo.x <= drawn->quads_hi.x)
      splats = hull(splats, box_rect(drawn->quads_lo, drawn->quads_hi));
  } else if (!bounds.empty) {
    splats = box_rect(bounds.lo - 0.5f * bounds.max_splat_radius,
                      bounds.hi + 0.5f * bounds.max_splat_radius);
  }
  // Ground: the square around the disc.
  PixelRect ground_rect;
  if (ground.enabled) {
    glm::vec3 e1, e2;
    plane_axes(ground.normal, e1, e2);
    ScreenBox box(camera);
    for (int k = 0; k < 4; ++k)
      box.add(ground.center +
              ground.radius * ((k & 1 ? 1.0f : -1.0f) * e1 + (k & 2 ? 1.0f : -1.0f) * e2));
    ground_rect = box.rect(kMarginPx);
  }
  const PixelRect shown = hull(splats, ground_rect);

  // Shadow map reads that can find a caster: the splats, and the ground points whose test
  // point p + n · offset lies in the light's view of the casters. Elsewhere every tap reads
  // the cleared depth 1 and the full shader's visibility is exactly 1. The casters' extent
  // across the light (their box, seen from the light) is grown by the taps' reach (one texel
  // each way, plus the 2×2 filter) and a texel of rounding; its four edges along the light
  // meet the raised ground in a parallelogram.
  PixelRect shadowed;
  if (shadow.enabled && !bounds.empty) {
    shadowed = splats;
    if (ground.enabled) {
      const glm::vec3 lo = bounds.lo - 0.5f * bounds.max_splat_radius,
                      hi = bounds.hi + 0.5f * bounds.max_splat_radius;
      glm::vec2 light_lo(1e30f), light_hi(-1e30f);
      for (int k = 0; k < 8; ++k) {
        const glm::vec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
        const glm::vec2 q(shadow.light.view * glm::vec4(corner, 1.0f));
        light_lo = glm::min(light_lo, q);
        light_hi = glm::max(light_hi, q);
      }
      light_lo -= 4.0f * shadow.texel;
      light_hi += 4.0f * shadow.texel;
      const glm::mat4 light_to_world = glm::inverse(shadow.light.view);
      const glm::vec3 dir = glm::normalize(glm::vec3(light_to_world * glm::vec4(0, 0, -1, 0)));
      const float along = glm::dot(dir, ground.normal);
      const glm::vec3 raised = ground.point + ground.normal * shadow.normal_offset;
      ScreenBox box(camera);
      if (std::abs(along) < 1e-4f) box.add(glm::vec3(NAN));  // grazing light: unbounded
      for (int k = 0; k < 4; ++k) {
        const glm::vec3 edge =
            glm::vec3(light_to_world * glm::vec4(k & 1 ? light_hi.x : light_lo.x,
                                                 k & 2 ? light_hi.y : light_lo.y, 0, 1));
        const float t = glm::dot(raised - edge, ground.normal) / along;
        box.add(edge + t * dir - ground.normal * shadow.normal_offset);
      }
      shadowed = hull(shadowed, box.rect(kMarginPx));
    }
    shadowed = intersect(shadowed, shown);
  }

  // With shadows the splats lie within `shadowed`.
  ShadingRegions out;
  if (!shadowed.empty()) out.shadowed.push_back(shadowed);
  if (shadowed.empty() && !splats.empty()) out.lit.push_back(splats);
  out.ground = subtract(shown, shadowed.empty() ? splats : shadowed);
  out.background = subtract(screen, shown);
  return out;
}

}  // namespace pba
