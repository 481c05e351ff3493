// Sums that do not depend on the thread count: fixed blocks are summed in parallel, then the
// block sums are added in block order (docs/design.md, Determinism). term(i) is called exactly
// once per i, so a caller may update element i inside it (ImplicitDamping fuses its sweeps so).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pba {

template <typename T, typename F>
T deterministic_sum(std::size_t n, F&& term, T zero = T{}) {
  constexpr std::size_t kBlock = 1024;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<T> partial(blocks, zero);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(blocks); ++b) {
    T s = zero;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) s += term(i);
    partial[b] = s;
  }
  T total = zero;
  for (const T& p : partial) total += p;
  return total;
}

}  // namespace pba
