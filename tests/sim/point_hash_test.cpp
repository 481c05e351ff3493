// The spatial hash finds exactly the pairs a brute-force search finds, in ascending order.
#include "sim/point_hash.h"

#include <gtest/gtest.h>

#include <random>

namespace pba {
namespace {

TEST(PointHash, NeighbourListsMatchBruteForceAndAscend) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Vec3> x(600);
  for (Vec3& p : x) p = Vec3(u(rng), u(rng) * 0.3, u(rng));
  std::vector<double> h(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) h[i] = 0.05 + 0.05 * (i % 3);
  auto reach = [&](std::size_t i, std::size_t j) { return 0.5 * (h[i] + h[j]); };
  PointHash hash;
  hash.build(x, 0.15);
  NeighborList l;
  hash.neighbor_lists(reach, l);
  ASSERT_EQ(l.size(), x.size());
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<std::uint32_t> expect;
    for (std::size_t j = 0; j < x.size(); ++j)
      if (j != i && (x[j] - x[i]).norm() < reach(i, j)) expect.push_back(j);
    const std::vector<std::uint32_t> got(l.index.begin() + l.offset[i],
                                         l.index.begin() + l.offset[i + 1]);
    EXPECT_EQ(got, expect) << "phyxel " << i;
    pairs += got.size();
  }
  EXPECT_GT(pairs, x.size());  // the test has neighbours to find
}

}  // namespace
}  // namespace pba
