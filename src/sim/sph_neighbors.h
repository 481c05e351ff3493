// SPH neighbourhoods in the CURRENT configuration, shared by heat diffusion and the fluid
// forces: each phyxel has a support H_i = kSupportPerSpacing * v_i^(1/3) (about 33 neighbours
// on a lattice), a pair uses the symmetric support H_ij = (H_i + H_j) / 2, and the lists are
// rebuilt from a spatial hash every step (phyxels of a liquid change neighbours as it flows).
// Pairs of different bodies are included: touching bodies exchange heat and liquids mix.
#pragma once

#include "sim/spatial_hash.h"

namespace pba {

class SphNeighbors {
 public:
  static constexpr double kSupportPerSpacing = 2.0;

  explicit SphNeighbors(const Phyxels& p);
  void rebuild(const Phyxels& p);

  const NeighborList& list() const { return list_; }
  double support(std::size_t i) const { return support_[i]; }
  // Symmetric in i and j, bit for bit (a + b == b + a in IEEE arithmetic).
  double pair_support(std::size_t i, std::size_t j) const {
    return 0.5 * (support_[i] + support_[j]);
  }
  double min_support() const { return min_support_; }

 private:
  std::vector<double> support_;
  double min_support_ = 0, max_support_ = 0;
  SpatialHash hash_;
  NeighborList list_;
};

}  // namespace pba
