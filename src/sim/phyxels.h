// Phyxel state as structure-of-arrays (docs/method.md "Phyxels"). Rest-state data is fixed except
// when a reference update (flow) rewrites it; the simulator owns the only instance.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "sim/kernel.h"
#include "sim/material.h"

namespace pba {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

// Rest-state neighbourhoods in compressed rows: neighbours of i are index[offset[i] ..
// offset[i+1]). The MLS vectors are not stored per edge (they would be most of the memory and
// of the memory traffic); they are rebuilt where needed from per-phyxel data:
//   d_ij = A_i^-1 x_ij w_ij = M_i x_ij w~_ij,  w~_ij = (h_i^2 - |x_ij|^2)^3,  M_i = c_i A_i^-1,
// where c_i is the constant factor of the poly6 kernel (sim/kernel.h), so w_ij = c_i w~_ij.
struct Neighborhoods {
  std::vector<std::uint32_t> offset;  // size n + 1
  std::vector<std::uint32_t> index;   // neighbour j of each edge
  std::vector<double> weight;         // w~_ij of each edge (constant between reference updates)
  std::vector<Mat3> moment_inverse;   // M_i = (sum_j x_ij x_ij^T w~_ij)^-1 (regularised)
  // Hourglass control (docs/physics.md): s_i, so that bond i -> j weighs w~_ij s_i. s_i = W_i^2
  // sum_j w~_ij / max(|x_ij|^2, floor_i), W_i = 1 / sum_j w~_ij: every bond of a row weighs as the
  // row's w~-weighted mean of the old per-bond 1 / |x_ij|^2, so the row's total is unchanged.
  std::vector<double> hourglass_scale;
  // With RestStateSettings::hourglass_sums only (else empty): sum_j w~_ij x_ij and
  // sum_j w~_ij q(x_ij) (the unregularised A_i, q = quadratic monomials), which turn the
  // hourglass sums of a row into the MLS sums the force pass makes anyway.
  std::vector<Vec3> rest_sum;
  std::vector<Vec6> rest_moment;
  // Second-order rows (one-sided neighbourhoods, docs/physics.md): d_ij gains N_i q(x_ij) w~_ij,
  // q the quadratic monomials. quadratic_row[i] indexes `quadratic`, or kNoQuadratic.
  static constexpr std::uint32_t kNoQuadratic = UINT32_MAX;
  std::vector<std::uint32_t> quadratic_row;  // size n
  std::vector<Mat36> quadratic;              // N_i of the second-order rows
  std::vector<Vec3> mls_sum;                 // sum_j d_ij = -d_ii (the own force's d)
  // d_ij of every edge of the second-order rows, so their gradient sums (a_j - a_i) d_ij^T
  // (9 accumulators instead of the 27 of g and g2): per pair of edges k, k + 1 of a row (the
  // force pass's pairs) x of both, then y, then z; an odd last edge's partner is zero. Row
  // `quad` starts at quadratic_mls_offset[quad] (a multiple of 6).
  std::vector<double> quadratic_mls;
  std::vector<std::uint32_t> quadratic_mls_offset;
  // Reverse adjacency for gathering: the phyxels i whose rows hold j, those with linear rows
  // first, then those with second-order rows, each ascending.
  std::vector<std::uint32_t> reverse_offset;  // size n + 1
  std::vector<std::uint32_t> reverse_source;  // i for each reverse entry
  std::vector<std::uint32_t> reverse_edge;    // the forward edge i -> j (its `weight`)

  std::size_t edge_count() const { return index.size(); }
  template <class A>
  void state(A& a) {  // sim/state_archive.h: a reference update rewrites all of it
    a(offset, index, weight, moment_inverse, hourglass_scale, rest_sum, rest_moment, quadratic_row,
      quadratic, mls_sum, reverse_offset, reverse_source, reverse_edge, quadratic_mls,
      quadratic_mls_offset);
  }
  // Unnormalised kernel w~ for squared distance r2 inside support^2 = h2 (0 outside).
  static double kernel_shape(double r2, double h2) { return poly6_falloff(h2 - r2); }
  // d_ij for phyxel i and its neighbour j (rest positions `rest`, supports `support`).
  Vec3 mls_vector(const std::vector<Vec3>& rest, const std::vector<double>& support, std::size_t i,
                  std::size_t j) const {
    const Vec3 x = rest[j] - rest[i];
    return moment_inverse[i] * (kernel_shape(x.squaredNorm(), support[i] * support[i]) * x);
  }
};

// Clamp ghosts (sim/clamp_mirror.h): ghost[k], a pinned phyxel, takes in the elastic forces the
// displacement u = -sum_e weight[e] u[source[e]] over e in [offset[k], offset[k+1]): minus the
// displacement at its mirror image, interpolated from free phyxels. Empty = none.
struct ClampGhosts {
  std::vector<std::uint32_t> ghost, offset{0}, source;
  std::vector<double> weight;
  bool empty() const { return ghost.empty(); }
};

struct Phyxels {
  // Rest state.
  std::vector<Vec3> rest;            // x_i
  std::vector<double> mass;          // m_i, fixed for the whole run
  std::vector<double> volume;        // v_i
  std::vector<double> support;       // h_i
  std::vector<double> mean_spacing;  // r_bar_i
  std::vector<std::uint16_t> body;   // object index
  std::vector<std::uint8_t> pinned;  // 1 = held at its rest position
  ClampGhosts ghosts;                // global indices
  // Dynamic state.
  std::vector<Vec3> position;  // x_i + u_i
  std::vector<Vec3> velocity;
  std::vector<Vec3> force;
  // Plastic Green strain eps_p (stress comes from eps - eps_p); empty unless a body is plastic.
  std::vector<Mat3> plastic_strain;
  // det of the deformation from the volume term's stress-free state to the rest state: a
  // reference update multiplies it by det F, so the volume term keeps the compression it
  // stored (sim/reference_update.h). Empty = 1 (no rebase yet).
  std::vector<double> rest_jacobian;
  // Heat and melting (empty unless the job has heat; see sim/heat.h).
  std::vector<double> temperature;      // K
  std::vector<double> liquid_fraction;  // 0 solid .. 1 liquid, from the melting range
  std::vector<double> stiffness_scale;  // multiplies E (and k_v, hourglass) in InternalForces

  std::size_t size() const { return rest.size(); }
  template <class A>
  void state(A& a) {  // sim/state_archive.h (the ghosts are fixed)
    a(rest, mass, volume, support, mean_spacing, body, pinned, position, velocity, force,
      plastic_strain, rest_jacobian, temperature, liquid_fraction, stiffness_scale);
  }
};

}  // namespace pba
