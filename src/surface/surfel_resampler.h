// Resampling of the multi-representation surface: keeps it covered and its density even.
//   - crowded surfels (closer than `crowded` * spacing to a lower-numbered one) are removed;
//   - gaps are filled: around every surfel with an uncovered spot on its tangent ring, and at
//     boundary phyxels with no surfel near, candidates are projected onto the implicit surface
//     and accepted where no surfel is within `accept` * spacing (repeated from the new
//     surfels until none is added); new surfels inherit colour and body from their parent;
//   - moved and new surfels are relaxed along the surface, then get normals from the PCA of
//     their neighbours (oriented by the field gradient) and coverage radii.
// Acceptance and removal run sequentially in index order, everything else in parallel loops
// that write only their own element: the same input gives the same surfels on any threads.
#pragma once

#include <vector>

#include "surface/implicit_surface.h"
#include "surface/surfels.h"

namespace pba {

struct ResampleSettings {
  double crowded = 0.5;  // of the spacing
  double accept = 1.0;   // of the spacing
  double ring = 1.1;     // distance of the split candidates from their parent, of the spacing
  int ring_points = 6;
  int fill_passes = 8;
  int relax_iterations = 2;
  int coverage_rank = 4;  // splat radius = factor * distance to the rank-th nearest surfel
  double coverage_factor = 1.15;
  double max_radius = 2.0;  // of the spacing: a stray surfel never becomes a large splat
};

struct ResampleStats {
  std::size_t crowded = 0, created = 0, seeded = 0;
  int passes = 0;
};

struct ResampleContext {
  std::vector<double> spacing;    // per body: target surfel spacing (m)
  std::vector<Color> mean_color;  // per body: colour for surfels with no parent nearby
  // Per body: kernel sum (FieldSample::weight) and relative kernel sum (FieldSample::fill)
  // above both of which a point lies inside material, not on its surface (the smoothed
  // distance also vanishes on spurious sheets just inside). Both: the kernel sum alone rises
  // on the surface of compressed material (a puddle), the relative one on thin sheets.
  std::vector<double> inside_weight, inside_fill;
  bool inside(const FieldSample& f, std::size_t body) const {
    return f.weight > inside_weight[body] && f.fill > inside_fill[body];
  }
  // Per body: relative kernel sum below which a point of phi = 0 is a spurious sheet at the
  // edge of the kernels' reach, not surface (phi = 0 also runs through the gap under two
  // bodies that touch, where only a few phyxels are in reach: splats on the ground).
  std::vector<double> stray_fill;
  // Inside another body's material, from the field of that body's phyxels (FieldFilter::
  // other_than): its kernel sums as above, or deeper than `other_depth` (|x - xbar| / rbar;
  // MultiSurfaceSettings::other_depth: the kernel sums alone miss points between the phyxels of a
  // single body).
  double other_depth = 0.5;
  bool inside_other(const FieldSample& f, std::size_t body) const {
    return f.defined && (inside(f, body) || f.depth < other_depth);
  }
  // A projection that ends here is not on the surface.
  bool off_surface(const FieldSample& f, std::size_t body) const {
    return inside(f, body) || (body < stray_fill.size() && f.fill < stray_fill[body]);
  }
};

// Where a boundary phyxel may need surface: a start point for the projection, the radius
// within which a surfel counts as covering it, and its body.
struct SurfaceSeed {
  Vec3 start;
  double cover_radius;
  std::uint16_t body;
};

// Per-surfel state for the resampler. Only moved and changed surfels (and the new ones) are
// tested for crowding and gaps: far from a change the displaced surfels are kept as they are,
// which keeps the cost proportional to the changed area, not to the whole surface.
enum SurfelState : std::uint8_t {
  kUntouched = 0,  // follows the displacement field, its neighbourhood unchanged
  kMoved = 1,      // moved by the implicit surface: relaxed, new normal and radius
  kChanged = 2,    // displaced, but stretched or compressed since it was last checked
};

// `touched[s]` is the SurfelState of each surfel; grows with the surfels (new ones are kMoved);
// `origin` is any per-surfel
// index (>= 0) the caller wants to follow through removal; a new surfel gets -2 - origin of
// the surfel it was split from (if that had one), else -1.
ResampleStats resample_surfels(Surfels& surfels, std::vector<std::uint8_t>& touched,
                               std::vector<std::int32_t>& origin, const ImplicitSurface& field,
                               const ResampleContext& ctx, const std::vector<SurfaceSeed>& seeds,
                               const ResampleSettings& s);

// Normal of a surfel (unit cross product of its axes).
inline Vec3 surfel_normal(const Surfels& s, std::size_t i) {
  return s.axis_u[i].cross(s.axis_v[i]).normalized();
}

}  // namespace pba
