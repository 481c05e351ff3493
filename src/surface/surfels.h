// Surfels: dense surface samples that carry the look of an object (docs/method.md "Surfaces").
// Rest-state data only; the deformed copy is made per output frame by SurfelDeformer.
#pragma once

#include <array>
#include <vector>

#include "geometry/solid.h"
#include "sim/phyxels.h"

namespace pba {

using Color = Eigen::Vector3f;

// Up to two clip lines of a splat in its own parameters (s, t), the ellipse c + s·u + t·v:
// the splat keeps a·s + b·t <= c for each line (a, b, c); (0, 0, 0) clips nothing. A line in
// (s, t) is carried by any linear map of the axes, so the rest state's lines hold for the
// deformed splat.
using ClipLines = std::array<Eigen::Vector3f, 2>;

struct Surfels {
  std::vector<Vec3> center;  // m_s, world space
  std::vector<Vec3> axis_u;  // tangent axes scaled by the splat radii
  std::vector<Vec3> axis_v;  // (cross(u, v) points out of the surface)
  std::vector<Color> color;  // linear RGB
  std::vector<std::uint16_t> body;
  // Per surfel, or empty: none is clipped (the multi surface's surfels, which it resamples).
  std::vector<ClipLines> clip;

  std::size_t size() const { return center.size(); }
  template <class A>
  void state(A& a) {  // sim/state_archive.h
    a(center, axis_u, axis_v, color, body);
  }
};

// Keeps element i of every array where keep[i] != 0, in order (all arrays as long as `keep`);
// returns how many are kept. The one way per-surfel arrays are thinned out.
template <typename... Arrays>
std::size_t compact(const std::vector<std::uint8_t>& keep, Arrays&... arrays) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (!keep[i]) continue;
    if (k != i) ((arrays[k] = arrays[i]), ...);
    ++k;
  }
  (arrays.resize(k), ...);
  return k;
}

// Tangent axes for a surfel with outward normal n and radius r: an orthonormal pair with
// cross(u, v) = n, scaled by r.
void tangent_axes(const Vec3& n, double r, Vec3* u, Vec3* v);

// The clip line of the splat (c, u, v) against the half-space m·x <= h: (m·u, m·v, h - m·c).
Eigen::Vector3f clip_line(const Vec3& c, const Vec3& u, const Vec3& v, const Vec3& m, double h);

// Splat radius per surfel for hole-free coverage: `factor` times the distance to the
// `rank`-th nearest surfel of the same set.
std::vector<double> coverage_radii(const std::vector<Vec3>& centers, int rank = 4,
                                   double factor = 1.15);

// Elliptical splat axes limited by the surface's curvature. A disc of radius r tangent to a
// surface that curves away with normal curvature κ stands out of it by r²κ/2 at its rim, and
// at the silhouette that rim shows past the outline. Per surfel, the shape operator is fitted
// to its neighbours' normals (those within its radius whose normals differ by less than 60°,
// so not across a crease), and each principal axis gets the radius
// clamp(√(2·tolerance·r/κ), min_fraction·r, r): the short axis lies along the direction of
// highest convex curvature. Flat and concave directions keep r. Writes the scaled axes, with
// cross(u, v) along the normal, and where `inset` is given the depth per surfel to sink its
// centre by (CurvatureLimit::inset).
struct CurvatureLimit {
  double tolerance = 0.03;    // largest rim height, as a fraction of the radius
  double min_fraction = 0.6;  // no axis shorter than this times the radius (coverage)
  // Depth to sink the centre along −n, as a fraction of the splat's highest rim height
  // (a_k²κ_k/2 over the convex axes): a secant disc whose rim meets the surface stands out
  // of it nowhere (measured: 0.9 keeps the bunny free of speckles, 1.0 does not).
  double inset = 0.9;
};
void curvature_limited_axes(const std::vector<Vec3>& centers, const std::vector<Vec3>& normals,
                            const std::vector<double>& radii, const CurvatureLimit& limit,
                            std::vector<Vec3>& axis_u, std::vector<Vec3>& axis_v,
                            std::vector<double>* inset = nullptr);

// Clip lines along thin rims, where the surface folds back within a splat's reach (an ear's
// rim, a paw's edge): a splat whose ellipse reaches, in some direction m of its tangent
// plane, past every surface point within `reach` radii of it (past their support
// m·x <= m·p + h) stands out beyond the rim there, and gets that support plane as a clip
// line, so it ends at the rim's outermost point. Flat and gently curved surfaces have points
// farther out in every direction and get none. `points` are the surfels' surface points
// (before the secant inset, which moves a centre along its normal and so changes no line);
// lines already in `clip` stay, and a rim line goes only into a free slot, more than 60° from
// the line there (a box's edge keeps its own).
struct RimClip {
  double reach = 2.0;     // the points' ball, in splat radii
  double min_cut = 0.05;  // least depth cut off the ellipse, in splat radii
};
void add_rim_clip_lines(const std::vector<Vec3>& points, const std::vector<Vec3>& axis_u,
                        const std::vector<Vec3>& axis_v, const std::vector<double>& radii,
                        const RimClip& rim, std::vector<ClipLines>& clip);

// Clip lines from the solid's own faces (Solid::supporting_faces): a splat on a mesh's
// convex patch that stands more than `offset` past a face's plane m·x <= h there (its smooth
// normal tilts it out of the coarse facets at a thin tip) gets the line of m·x <= h + offset,
// in (s, t) of the splat (c, u, v), where it stands out by more than `min_cut`, deepest first,
// into the free slots of `lines`, more than 60° from the line already there. All lengths in
// splat radii r.
struct FaceClip {
  double reach = 2.0;    // the faces' reach, as the rim lines' ball
  double offset = 0.05;  // how far past a face the splat may reach
  double min_cut = 0.05;
};
void add_face_clip_lines(const Vec3& c, const Vec3& u, const Vec3& v, double r,
                         const std::vector<ClipPlane>& faces, const FaceClip& face,
                         ClipLines& lines);

}  // namespace pba
