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
  build_mirror();
}

void SphNeighbors::build_mirror() {
  // Rows are ascending, so visiting the pairs (i, j) by ascending i meets the entries of row j
  // in order: next[j] is where i must sit in row j.
  const std::size_t n = list_.size();
  std::vector<std::uint32_t> next(list_.offset.begin(), list_.offset.end() - (n > 0));
  mirror_.resize(list_.edge_count());
  upper_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    // The entries below i were placed by the lower rows: next[i] has passed them.
    upper_[i] = next[i];
    for (std::uint32_t e = list_.offset[i]; e < list_.offset[i + 1]; ++e) {
      const std::uint32_t j = list_.index[e], m = next[j]++;
      if (m >= list_.offset[j + 1] || list_.index[m] != i)
        throw InternalError("SPH neighbours: the lists are not symmetric");
      mirror_[e] = m;
    }
  }
}

}  // namespace pba
