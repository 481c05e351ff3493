// Deformation gradients of the current positions against the original rest state, measured
// directly over the original MLS rows. After reference updates the surfels stay bound to the
// original rest state; the simulator's F G (sim/reference_update.h) is a product of one noisy
// MLS fit per rebase, and that product drifts away from the actual map from the origin: the
// first-order surfel term (F G - I)(m_s - x_j) then crumples the surface where the body bent.
// A fit of the current displacement against the original neighbourhoods has only the noise of
// the current positions, and is exact for any affine motion, however many rebases came before.
#pragma once

#include <vector>

#include "sim/phyxels.h"

namespace pba {

class OriginGradient {
 public:
  // `p` and `nb` at the original rest state (before any reference update).
  OriginGradient(const Phyxels& p, const Neighborhoods& nb);

  const std::vector<Vec3>& origin() const { return origin_; }
  // F_i = I + sum_j (u_j - u_i) d_ij^T with u = position - origin, for the phyxels of the bodies
  // flagged in `bodies` (one flag per body); the others get `fallback[i]`.
  void compute(const Phyxels& p, const std::vector<std::uint8_t>& bodies,
               const std::vector<Mat3>& fallback, std::vector<Mat3>& out);

 private:
  std::vector<Vec3> origin_;
  std::vector<std::uint32_t> offset_, index_;
  std::vector<double> weight_, self_weight_;  // kernel w~_ij of the rows, and w~_ii
  std::vector<Mat3> scratch_;                 // unsmoothed F
  std::vector<Vec3> d_;  // d_ij of the original rows (sim/phyxels.h), second order included
};

}  // namespace pba
