// Splat selection on the CPU, before upload. llvmpipe's vertex stage runs in one thread at a
// fixed cost per vertex, culled or not, so dropping the half of a closed surface that faces
// away (one dot product per splat) saves that half of the vertex work. The splats that stay
// are split by their size on screen: small ones away from the image border are drawn as one
// point each (splat_point.vert.glsl; a third of the cost of a quad in llvmpipe), the rest as
// quads (splat.vert.glsl). The vertex shaders still cull too; order is kept within each
// group, so results stay deterministic.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "render/splat_frame.h"
#include "render/tile_mask.h"
#include "render/view_setup.h"

namespace pba {

struct SplatArrays {
  std::vector<glm::vec3> centers, axis_u, axis_v, colors;
  std::vector<SplatClip> clips;  // empty where the frame has none
  size_t size() const { return centers.size(); }
  void clear();
  void push_back(const SplatFrame& frame, size_t i);
};

// Pixels of margin around every projected bound: float rounding of the projection and the
// affine (point) approximation of the splats' images stay far below it.
constexpr float kMarginPx = 3.0f;
// The margin around each point's square where DrawnSplats records it: kMarginPx, the
// prefilter radius and the points' affine error.
inline float drawn_margin_px(float prefilter_px) {
  return kMarginPx + prefilter_px + 2.0f;
}

// Where selected splats can cover pixels: the screen box of the points' squares (window
// coordinates, pixels; in an orthographic view the quads' too, whose image is exactly affine)
// and the tiles they touch, grown by drawn_margin_px, and the world box of the other quads'
// splats, each centre ± 1.5 radii (which holds c + s·u + t·v, s² + t² ≤ 1; the quads'
// prefilter stretch is a pixel or two on screen). Empty boxes (lo > hi) when there are none.
struct DrawnSplats {
  glm::vec2 points_lo{1e30f}, points_hi{-1e30f};
  TileMask point_tiles;
  // The tiles of the points that may hold an outline of the splat surface (kOutlineCosine):
  // where the shading pass's edge anti-aliasing is drawn. The quads' box counts as outline.
  TileMask outline_tiles;
  glm::vec3 quads_lo{1e30f}, quads_hi{-1e30f};
  // Nothing drawn yet in `view`.
  void reset(const View& view);
  void merge(const DrawnSplats& other);  // of the same view
};

struct SplatSelection {
  SplatArrays points, quads;
  DrawnSplats drawn;
};

// A closed surface's outline (its silhouette, an occluding contour) lies where it is seen
// edge-on, or along a sharp edge: a point whose normal makes a cosine below this with the view
// ray, or that has clip lines, may hold one; the others lie inside the surface's image. On the
// quality jobs and the demo's frames 0, 12 and 60, 0.1 already gives the same pixels as edge
// anti-aliasing on every splat tile (0 does not); 0.3 leaves a margin for other shapes.
constexpr float kOutlineCosine = 0.3f;

// Largest splat radius, in pixels, drawn as a point: the affine image of a splat is exact to
// a small fraction of a pixel below it, and the point size stays far under llvmpipe's 255.
constexpr float kMaxPointRadiusPx = 24.0f;

// The splats begin..end-1 of `frame` whose normal cross(u, v) faces the viewer of `view`, in
// their original order, split into points and quads, and where they lie (`out.drawn`): a
// perspective eye at `eye`, or (orthographic) a viewer looking along `view_direction`.
// `prefilter_px` is the screen-space prefilter radius.
void select_front_facing_perspective(const SplatFrame& frame, size_t begin, size_t end,
                                     const glm::vec3& eye, const View& view, float prefilter_px,
                                     SplatSelection& out);
void select_front_facing_orthographic(const SplatFrame& frame, size_t begin, size_t end,
                                      const glm::vec3& view_direction, const View& view,
                                      float prefilter_px, SplatSelection& out);

}  // namespace pba
