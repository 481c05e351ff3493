// Displacement approach (docs/method.md "Surfaces"): each surfel follows the first-order MLS
// field of its nearby phyxels, u_s = sum_j w_sj (u_j + grad u_j (m_s - x_j)) / sum_j w_sj, with
// weights fixed in the rest state; its tangent axes are mapped by the interpolated deformation
// gradient, so circular splats become ellipses. Runs once per output frame, never per substep.
#pragma once

#include <vector>

#include "surface/surfel_binding.h"
#include "surface/surfels.h"

namespace pba {

struct DeformedSurfels {
  std::vector<Vec3> center, axis_u, axis_v;
};

class SurfelDeformer {
 public:
  // `body_begin` delimits each body's phyxels (as in Simulator::body_begin()).
  SurfelDeformer(const Phyxels& p, const std::vector<std::size_t>& body_begin,
                 const Surfels& surfels);

  // `gradients` are the phyxels' deformation gradients F_j for the current positions.
  void deform(const Phyxels& p, const std::vector<Mat3>& gradients, const Surfels& surfels,
              DeformedSurfels& out) const;
  // The same against the rest positions the weights were built on (`rest`, e.g. the original
  // ones after a reference update) with `gradients` relative to them.
  void deform(const Phyxels& p, const std::vector<Vec3>& rest, const std::vector<Mat3>& gradients,
              const Surfels& surfels, DeformedSurfels& out) const;

 private:
  std::vector<BindingRow> row_;  // per surfel
};

}  // namespace pba
