// SPH neighbourhoods in the CURRENT configuration, shared by heat diffusion and the fluid
// forces: each phyxel has a support H_i = kSupportPerSpacing * v_i^(1/3) (about 33 neighbours
// on a lattice), a pair uses the symmetric support H_ij = (H_i + H_j) / 2, and the lists are
// kept as Verlet lists: built from a spatial hash with a skin and rebuilt only once some phyxel
// has moved half the skin since the last build (phyxels of a liquid change neighbours as it
// flows). The lists are a superset of the pairs within H_ij: every user evaluates kernels that
// vanish outside H_ij.
// Pairs of different bodies are included: touching bodies exchange heat and liquids mix.
#pragma once

#include "sim/point_hash.h"

namespace pba {

class SphNeighbors {
 public:
  static constexpr double kSupportPerSpacing = 2.0;
  static constexpr double kSkin = 0.15;  // of the largest support

  explicit SphNeighbors(const Phyxels& p);
  // Rebuilds the lists if a phyxel has moved more than half the skin since the last build.
  void update(const Phyxels& p);
  std::size_t rebuilds() const { return rebuilds_; }

  const NeighborList& list() const { return list_; }
  // mirror()[e] is the edge of the same pair in the other phyxel's row: the lists are symmetric
  // (a pair is kept on its squared distance and H_ij, both the same bits from either end), so a
  // pair's terms can be computed once and written to both rows.
  const std::vector<std::uint32_t>& mirror() const { return mirror_; }
  // The first edge of row i whose neighbour has a higher index (rows are ascending).
  std::uint32_t upper(std::size_t i) const { return upper_[i]; }
  double support(std::size_t i) const { return support_[i]; }
  // Symmetric in i and j, bit for bit (a + b == b + a in IEEE arithmetic).
  double pair_support(std::size_t i, std::size_t j) const {
    return 0.5 * (support_[i] + support_[j]);
  }
  double min_support() const { return min_support_; }

  // Its evolving state (sim/state_archive.h): the list of the last build.
  template <class A>
  void state(A& a) {
    a(support_, min_support_, max_support_, skin_, built_at_, rebuilds_, hash_, list_);
    if constexpr (A::reading) build_mirror();
  }

 private:
  std::vector<double> support_;
  void rebuild(const Phyxels& p);
  void build_mirror();

  double min_support_ = 0, max_support_ = 0, skin_ = 0;
  std::vector<Vec3> built_at_;  // positions at the last build
  std::size_t rebuilds_ = 0;
  PointHash hash_;
  NeighborList list_;
  std::vector<std::uint32_t> mirror_, upper_;
};

}  // namespace pba
