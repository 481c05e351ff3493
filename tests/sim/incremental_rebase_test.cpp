// A rebase searches anew only the rows whose neighbourhood moved (sim/reference_update.h,
// RestStateSettings::rebase_keep). Against a full rebuild (rebase_keep = 0) of the same states:
// the part that flowed is rebuilt bit for bit, the rest is kept, and the deformation gradient of
// a test field differs by no more than a small multiple of rebase_keep, also after repeated
// rebases whose motions each stay under the threshold but add up over it. The stated tolerance:
// |F_incremental - F_full| <= 3 rebase_keep |G| for an affine field u = G x (A_i = sum w x x^T
// changes by about twice the strain that a kept row missed). The rows kept do not depend on the
// thread count.
#include <gtest/gtest.h>
#include <omp.h>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

constexpr double kSpacing = 0.01;

SimulationSetup box(double keep) {
  SimulationSetup s = test::single_body(test::lattice_box(12, 12, 12, kSpacing, 0.2, 7));
  s.rest.rebase_keep = keep;
  return s;
}

// Moves every phyxel by `move` from its rest position and rebases.
template <class Move>
void rebase(Simulator& sim, Move move) {
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = p.rest[i] + move(p.rest[i]);
  sim.rebase_bodies({1});
}

// max_i |F_a - F_b| over |G| for the affine field u = G x on the rest state. Every exact row
// (linear or second-order) reproduces it, so this is the error of the kept rows alone. (A field
// with curvature would also see rows that a full rebuild turns from linear to second-order or
// back as the positions change slightly: both are right, and they differ by the curvature.)
double gradient_difference(Simulator& a, Simulator& b) {
  Mat3 g;
  g << 0.02, -0.01, 0.005, 0.015, -0.02, 0.01, -0.005, 0.03, 0.01;
  std::vector<Mat3> f[2];
  Simulator* sims[2] = {&a, &b};
  for (int k = 0; k < 2; ++k) {
    Phyxels& p = sims[k]->mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = p.rest[i] + g * p.rest[i];
    f[k] = sims[k]->deformation_gradients();
    p.position = p.rest;
  }
  double diff = 0;
  for (std::size_t i = 0; i < f[0].size(); ++i) diff = std::max(diff, (f[0][i] - f[1][i]).norm());
  return diff / g.norm();
}

std::size_t rows_rebuilt(const Simulator& sim) {
  return sim.reference_update()->records().back().rows_rebuilt;
}

// A rigid shift, a strain of 1e-4 everywhere (under the threshold) and a shear of 5 % in the
// slab x < 3 cm (the flow): the slab and its neighbours are rebuilt exactly as a full rebuild
// builds them, the rest keeps its rows, and F agrees within the tolerance (measured: 0.46
// rebase_keep).
TEST(IncrementalRebase, RebuildsTheFlowedPartAndAgreesWithAFullRebuild) {
  const double keep = 1e-3;
  Simulator part(box(keep)), full(box(0.0));
  const auto move = [](const Vec3& x) {
    Vec3 u = Vec3(0.003, -0.002, 0.001) + 1e-4 * x;
    if (x.x() < 0.03) u.y() += 0.05 * (0.03 - x.x());
    return u;
  };
  rebase(part, move);
  rebase(full, move);
  const std::size_t n = part.phyxels().size();
  EXPECT_EQ(rows_rebuilt(full), n);
  EXPECT_GT(rows_rebuilt(part), n / 5);  // the slab is a quarter of the box
  EXPECT_LT(rows_rebuilt(part), n / 2);
  // Rebuilt rows are the full rebuild's, bit for bit (same neighbours, same A^-1).
  const Neighborhoods &a = part.neighborhoods(), &b = full.neighborhoods();
  std::size_t same = 0;
  for (std::size_t i = 0; i < n; ++i)
    same += a.moment_inverse[i] == b.moment_inverse[i] &&
            std::equal(a.index.begin() + a.offset[i], a.index.begin() + a.offset[i + 1],
                       b.index.begin() + b.offset[i], b.index.begin() + b.offset[i + 1]);
  EXPECT_GE(same, rows_rebuilt(part));
  EXPECT_LT(gradient_difference(part, full), 3 * keep);
}

// Ten rebases, each stretching the box by 4e-4 (under the threshold alone): the drift bound adds
// them up, so rows are rebuilt every third rebase or so and the kept rows never fall more than
// the threshold behind (measured: at most 2.0 rebase_keep). Compared with the threshold alone,
// each motion would keep every row for ever, and the difference would grow by about 0.6
// rebase_keep per rebase (as in the first two here, which keep every row), past the tolerance
// by the sixth.
TEST(IncrementalRebase, MotionsUnderTheThresholdAddUp) {
  const double keep = 1e-3;
  Simulator part(box(keep)), full(box(0.0));
  std::size_t rebuilt = 0;
  double worst = 0;
  for (int k = 0; k < 10; ++k) {
    const auto stretch = [](const Vec3& x) { return Vec3(4e-4 * x.x(), 0, -2e-4 * x.z()); };
    rebase(part, stretch);
    rebase(full, stretch);
    rebuilt += rows_rebuilt(part);
    worst = std::max(worst, gradient_difference(part, full));
  }
  const std::size_t n = part.phyxels().size();
  EXPECT_GT(rebuilt, 2 * n);
  EXPECT_LT(rebuilt, 6 * n);
  EXPECT_LT(worst, 3 * keep);
}

// Which rows are kept, and what they hold, does not depend on the thread count.
TEST(IncrementalRebase, SameRowsForAnyThreadCount) {
  const auto move = [](const Vec3& x) {
    Vec3 u = 1e-4 * x;
    if (x.x() < 0.04) u.z() += 0.05 * (0.04 - x.x());
    return u;
  };
  Neighborhoods nb[2];
  std::size_t rebuilt[2];
  const int threads = omp_get_max_threads();
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k == 0 ? 1 : 2);
    Simulator sim(box(1e-3));
    rebase(sim, move);
    rebase(sim, move);
    nb[k] = sim.neighborhoods();
    rebuilt[k] = rows_rebuilt(sim);
  }
  omp_set_num_threads(threads);
  EXPECT_LT(rebuilt[0], nb[0].offset.size() - 1);  // some rows were kept
  EXPECT_EQ(rebuilt[0], rebuilt[1]);
  EXPECT_EQ(nb[0].index, nb[1].index);
  EXPECT_EQ(nb[0].weight, nb[1].weight);
  EXPECT_EQ(nb[0].mls_sum, nb[1].mls_sum);
  for (std::size_t i = 0; i < nb[0].moment_inverse.size(); ++i)
    ASSERT_EQ(nb[0].moment_inverse[i], nb[1].moment_inverse[i]) << "row " << i;
}

}  // namespace
}  // namespace pba
