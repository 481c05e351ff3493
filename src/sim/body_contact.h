// Contact between different bodies at phyxel level: pairs of phyxels of different objects closer
// than the sum of their contact radii (half their spacing) repel with a damped penalty spring and
// Coulomb friction. Pairs are found with a spatial hash rebuilt every substep. Each phyxel sums
// its own pairs in a fixed order (gathered, not scattered), and f_ij = -f_ji to the bit, so
// momentum is conserved exactly. The spring is as stiff as the time step allows
// (omega dt = 0.5), so contact never limits the step.
//
// Self-contact: in a body that can flow (self_contact[b]), distant parts of the same body meet
// too: same-body pairs take part unless they are rest neighbours (j in N_i or i in N_j, a
// symmetric test, so f_ij = -f_ji still holds); the elastic forces already act between those.
#pragma once

#include <span>
#include <vector>

#include "sim/phyxels.h"

namespace pba {

// Contact radius of a phyxel: about half the lattice spacing (r_bar is ~1.26 spacings).
inline double contact_radius(const Phyxels& p, std::size_t i) {
  return 0.4 * p.mean_spacing[i];
}

class BodyContact {
 public:
  // `self_contact` has one flag per body (empty = none); `nb` is read at each call, so a
  // reference update's new neighbours are seen.
  BodyContact(const Phyxels& p, const Neighborhoods& nb, double friction,
              std::vector<std::uint8_t> self_contact = {});
  // Sets the contact radii (contact_radius() of each phyxel, or after a reference update the
  // simulator's, which follow the phyxel volumes).
  void update_radii(const Phyxels& p);
  void update_radii(std::span<const double> radius);
  // Adds contact forces for the current positions and velocities at step dt.
  void add_forces(const Phyxels& p, double dt, std::span<Vec3> force);

 private:
  void build_hash(const Phyxels& p);
  // Same-body pair that the contact skips: no self-contact for the body, or rest neighbours.
  bool skip_same_body(const Phyxels& p, std::size_t i, std::size_t j) const;

  const Neighborhoods& nb_;
  std::vector<std::uint8_t> self_contact_;
  double friction_;
  double cell_ = 0;                   // hash cell size: the largest contact distance
  std::vector<double> radius_;        // contact radius per phyxel
  std::vector<std::uint64_t> key_;    // cell key per phyxel
  std::vector<std::uint32_t> order_;  // phyxels sorted by (cell key, index)
  std::vector<std::uint64_t> sorted_keys_;
};

}  // namespace pba
