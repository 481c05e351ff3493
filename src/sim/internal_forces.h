// Elastic forces of all phyxels (docs/method.md): MLS deformation gradient F_i, Green strain, Hooke
// stress, the optional volume-conservation term and hourglass control, all derived from one
// energy U = sum_i v_i (Psi_elastic + Psi_volume + Psi_hourglass) so forces are -dU/dx exactly.
//
// Forces are gathered, not scattered (docs/design.md, Determinism): pass 1 computes each phyxel's
// first-Piola-like matrix Pv_i = dU_i/dF_i and its own force; pass 2 lets every phyxel j sum the
// contributions -Pv_i d_ij of the phyxels i whose neighbourhood holds it, in order of i.
// d_ij = w~_ij (M_i x_ij [+ N_i q(x_ij)]) is rebuilt on the fly (see Neighborhoods; pass 1 of a
// second-order row reads its stored d_ij), so pass 1 keeps Q_i = Pv_i M_i (and R_i = Pv_i N_i
// on second-order rows) and pass 2 only needs x_ij, w~_ij and Q_i (second-order sources, and
// all sources in the viscous pass: their terms folded, fold_source): no per-edge
// floating-point arrays besides w~ and the second-order rows' d_ij. Hourglass control weighs every
// bond of row i by one row scalar beta_i times w~_ij, so its row terms are sums pass 1 makes
// anyway, and pass 2 adds beta_i and the field at i to what it reads. Both passes work on two
// edges per SSE2 instruction in a fixed order (internal_forces.cpp).
#pragma once

#include <span>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

struct EnergyParts {
  double elastic = 0, volume = 0, hourglass = 0;
  double total() const { return elastic + volume + hourglass; }
  EnergyParts& operator+=(const EnergyParts& o) {
    elastic += o.elastic, volume += o.volume, hourglass += o.hourglass;
    return *this;
  }
};

class InternalForces {
 public:
  // `materials` is viewed, not copied (sim/material.h): it must outlive this stage.
  InternalForces(const Phyxels& p, const Neighborhoods& nb, const MaterialTable& materials);
  InternalForces(const Phyxels&, const Neighborhoods&, MaterialTable&&) = delete;

  // Overwrites `force` with the internal elastic forces for the current positions.
  void compute(const Phyxels& p, std::span<Vec3> force);
  // Viscous (Kelvin-Voigt) forces for the velocity field `v` at the deformation of the last
  // compute(): linear in v, used by the damping stage.
  void viscous(const Phyxels& p, std::span<const Vec3> v, std::span<Vec3> force);
  // `weight` (empty = all 1) scales each phyxel's share: the watchdog weighs the stiffness
  // regained by cooling phyxels with it.
  EnergyParts energy(const Phyxels& p, std::span<const double> weight = {}) const;
  // F_i for the current positions (computed on demand; frames and diagnostics).
  std::vector<Mat3> deformation_gradients(const Phyxels& p) const;
  // det F_i for the current positions (the watchdog's inversion test without 72 B per phyxel).
  std::vector<double> gradient_determinants(const Phyxels& p) const;

  // Keep F_i of every compute() for last_gradients(). Damping keeps them anyway (the viscous
  // pass reads them); an elastic job does not hold the 72 B per phyxel.
  void keep_gradients();
  // F_i of the last compute() (the plasticity stage reads them after the force pass); empty
  // unless kept.
  const std::vector<Mat3>& last_gradients() const { return f_; }
  bool has_volume_term() const { return has_volume_; }
  bool has_hourglass() const { return has_hourglass_; }
  bool has_damping() const { return has_damping_; }
  std::size_t state_bytes() const;  // capacity of the per-phyxel work arrays

 private:
  // Q_i, R_i and (into force[i], for the gather to complete) the own force of row i from all of
  // dU_i/dF_i (see set_row in the .cpp).
  void set_row(std::size_t i, const Mat3& dudf, const Vec3& direct, std::span<Vec3> force);
  Mat3 gradient(const Phyxels& p, std::span<const Vec3> position, std::size_t i) const;
  // out[i] = of(F_i) at the current positions.
  template <class T, class Of>
  std::vector<T> at_current_positions(const Phyxels& p, Of of) const;
  // Clamp ghosts (Phyxels::ghosts): `field` (positions, or velocities) with each ghost set to
  // minus the displacement (or velocity) at its mirror image, in `out`; `field` itself without
  // ghosts.
  std::span<const Vec3> with_ghosts(const Phyxels& p, std::span<const Vec3> field, bool positions,
                                    std::vector<Vec3>& out) const;
  // Chain rule of u_ghost = -sum_e w_e u_source(e): each source gets -w_e times the ghost's
  // force (serial: several ghosts share sources).
  void fold_ghost_forces(const Phyxels& p, std::span<Vec3> force) const;
  // A ghost's row: no stress, no own force (F = I for the plasticity stage).
  void skip_row(std::size_t i, std::span<Vec3> force) {
    if (!f_.empty()) f_[i] = Mat3::Identity();
    q_[i].setZero();
    force[i].setZero();
    if (const std::uint32_t quad = nb_.quadratic_row[i]; quad != Neighborhoods::kNoQuadratic)
      r_[quad].setZero(), quadratic_source_[quad].setZero();
    if (!hourglass_beta_.empty()) hourglass_beta_[i] = 0;
    if (!source_.empty()) source_[i].setZero();
  }
  // `hourglass_field` empty = no hourglass term; else the positions (elastic pass) or the
  // velocities (viscous pass) of the last row pass.
  void gather(const Phyxels& p, std::span<Vec3> force, std::span<const Vec3> hourglass_field) const;
  // G_i (into q_) and c_i (returned) of row i for the gathers' folded sources (see the .cpp);
  // beta_a = beta_i times the hourglass field at i.
  Vec3 fold_source(const Phyxels& p, std::size_t i, const Vec3& beta_a);
  // The viscous pass's gather, with the sources' terms folded (see the .cpp).
  template <bool kHourglass>
  void gather_viscous(const Phyxels& p, std::span<Vec3> force, std::span<const Vec3> v) const;

  const Neighborhoods& nb_;
  const MaterialTable& materials_;
  bool has_volume_ = false, has_hourglass_ = false, has_damping_ = false;
  std::vector<Mat3> f_;  // F_i of the last compute(), if kept (keep_gradients)
  // beta_i = k_i v_i hourglass_scale_i of the hourglass term in the last pass (elastic or
  // viscous; 0 = none), for the gather. Empty without hourglass control.
  std::vector<double> hourglass_beta_;
  std::vector<Mat3> q_;   // Q_i = v_i dPsi/dF_i M_i: Pv_i d_ij = Q_i x_ij w~_ij
  std::vector<Mat36> r_;  // R = dU_i/dF_i N_i of the second-order rows (Neighborhoods)
  // After a viscous pass q_ holds G_i and source_ c_i of fold_source (damping only), in
  // coordinates centred on the rest position of each body's first phyxel (body_origin_); after
  // an elastic pass q_ holds G_i on the second-order rows and quadratic_source_ their c_i.
  std::vector<Vec3> source_;
  std::vector<Vec3> quadratic_source_;
  std::vector<std::uint32_t> body_origin_;
  // Clamp ghosts: their rows carry no energy (the wall is not part of the body).
  std::vector<std::uint8_t> is_ghost_;
  std::vector<Vec3> mirrored_;
};

}  // namespace pba
