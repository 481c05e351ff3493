// Local measure of topological change (docs/method.md "Surfaces", multi-representation approach):
// the eigen-analysis of the covariance of each phyxel's current neighbourhood. Inside the
// material the neighbours fill a ball around the phyxel and the covariance is nearly isotropic
// (lambda_min / lambda_max near 1); on a free surface they fill about half a ball and the
// smallest eigenvalue, along the normal, drops to a third of the others. A phyxel whose
// boundary-ness differs from what it had at the start went from inside to boundary (a tear,
// a split) or from boundary to inside (a merge): there the implicit surface wins.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/point_hash.h"

namespace pba {

struct NeighborhoodShape {
  double isotropy = 1;          // lambda_min / lambda_max of the weighted covariance
  double planarity = 1;         // lambda_mid / lambda_max
  Vec3 outward = Vec3::Zero();  // unit vector from the neighbourhood's centroid to the point
};

// For every point of `hash`, over the neighbours within radius[i] (kernel (1 - r^2/h^2)^3,
// the point itself included).
std::vector<NeighborhoodShape> neighborhood_shapes(const PointHash& hash,
                                                   const std::vector<double>& radius);

// Change of shape between two neighbourhoods: the larger change of the two eigenvalue ratios
// (inside -> half ball changes lambda_min / lambda_max by about 0.5; half ball -> quarter
// ball, a tear along a free surface, changes lambda_mid / lambda_max by about as much).
inline double shape_change(const NeighborhoodShape& a, const NeighborhoodShape& b) {
  return std::max(std::abs(a.isotropy - b.isotropy), std::abs(a.planarity - b.planarity));
}

// Boundary-ness in [0, 1]: 0 at isotropy >= interior, 1 at isotropy <= boundary, linear between.
inline double boundaryness(double isotropy, double interior, double boundary) {
  const double t = (interior - isotropy) / (interior - boundary);
  return t < 0 ? 0.0 : t > 1 ? 1.0 : t;
}

}  // namespace pba
