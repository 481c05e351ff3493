#include "sim/sph_neighbors.h"

#include <cmath>

#include "util/error.h"

namespace pba {

SphNeighbors::SphNeighbors(const Phyxels& p) {
  support_.resize(p.size());
  min_support_ = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i) {
    support_[i] = kSupportPerSpacing * std::cbrt(p.volume[i]);
    min_support_ = std::min(min_support_, support_[i]);
    max_support_ = std::max(max_support_, support_[i]);
  }
  if (!(max_support_ > 0)) throw InternalError("SPH neighbours: phyxels without volume");
  rebuild(p);
}

void SphNeighbors::rebuild(const Phyxels& p) {
  hash_.build(p.position, max_support_);
  hash_.neighbor_lists(
      p.position, [&](std::size_t i, std::size_t j) { return pair_support(i, j); }, list_);
}

}  // namespace pba
