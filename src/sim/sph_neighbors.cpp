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
  skin_ = kSkin * max_support_;
  rebuild(p);
}

void SphNeighbors::update(const Phyxels& p) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  double moved2 = 0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    moved2 = std::max(moved2, (p.position[i] - built_at_[i]).squaredNorm());
  if (4 * moved2 >= skin_ * skin_) rebuild(p);
}

void SphNeighbors::rebuild(const Phyxels& p) {
  hash_.build(p.position, max_support_ + skin_);
  hash_.neighbor_lists([&](std::size_t i, std::size_t j) { return pair_support(i, j) + skin_; },
                       list_);
  built_at_ = p.position;
  ++rebuilds_;
}

}  // namespace pba
