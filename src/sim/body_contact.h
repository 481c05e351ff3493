// Contact between different bodies at phyxel level: pairs of phyxels of different objects closer
// than the sum of their contact radii (half their spacing) repel with a damped penalty spring and
// Coulomb friction. Candidate pairs are kept as Verlet lists: built from a spatial hash with a
// skin of half the largest contact distance, and rebuilt only once two phyxels may have moved
// half the skin towards each other since (a common motion, as of falling bodies, does not
// count; or once the radii or rest neighbours changed), so a body at rest costs one distance per
// candidate, and a plastic body's candidate list, which skips rest neighbours, is almost empty
// until it folds onto itself. Only the phyxels near another body's bounding box (and those of
// bodies with self-contact) go into the hash. Each phyxel sums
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
#include "sim/point_hash.h"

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

  // Skin of the candidate lists, as a fraction of the largest contact distance 2 r_max.
  static constexpr double kSkin = 0.5;
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t candidate_count() const { return candidates_.edge_count(); }

  // Its evolving state (sim/state_archive.h): the lists of the last build.
  template <class A>
  void state(A& a) {
    a(radius_, stale_, skin_, built_at_, rebuilds_, hash_, candidates_);
  }

 private:
  void rebuild(const Phyxels& p);
  std::vector<std::uint32_t> participants(const Phyxels& p, double margin) const;
  bool moved_half_skin(const Phyxels& p) const;
  // Same-body pair that the contact skips: no self-contact for the body, or rest neighbours.
  bool skip_same_body(const Phyxels& p, std::size_t i, std::size_t j) const;

  const Neighborhoods& nb_;
  std::vector<std::uint8_t> self_contact_;
  double friction_;
  double skin_ = 0;             // added to every pair's reach in the lists
  std::vector<double> radius_;  // contact radius per phyxel
  bool stale_ = true;           // radii or rest neighbours changed since the last build
  std::vector<Vec3> built_at_;  // positions at the last build
  std::size_t rebuilds_ = 0;
  PointHash hash_;
  NeighborList candidates_;  // pairs within reach + skin at the last build, ascending
};

}  // namespace pba
