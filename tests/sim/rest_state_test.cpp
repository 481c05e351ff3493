// Rest state (sim/rest_state.h): rebuilding some bodies leaves the others' rows as they were,
// second-order rows included.
#include "sim/rest_state.h"

#include <gtest/gtest.h>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

// Two boxes; a rebase of the first one only (sim/reference_update.h) keeps the second one's
// rows: the same M_i (there the second-order L_i) and the same N_i, so the gradient stays
// exact for affine fields at every phyxel of both bodies.
TEST(RestState, RebuildKeepsTheOtherBodiesSecondOrderRows) {
  SimulationSetup s = test::single_body(test::lattice_box(5, 4, 4, 0.1, 0.2, 1));
  BodySetup second = test::lattice_box(5, 4, 4, 0.1, 0.2, 2);
  for (Vec3& x : second.rest) x += Vec3(1, 0, 0);
  s.bodies.push_back(second);
  Simulator sim(s);
  const Neighborhoods before = sim.neighborhoods();
  sim.rebase_bodies({1, 0});
  const Neighborhoods& after = sim.neighborhoods();
  const std::size_t first = test::lattice_box(5, 4, 4, 0.1, 0.2, 1).rest.size();
  std::size_t rows = 0;
  for (std::size_t i = first; i < sim.phyxels().size(); ++i) {
    ASSERT_EQ(after.quadratic_row[i] == Neighborhoods::kNoQuadratic,
              before.quadratic_row[i] == Neighborhoods::kNoQuadratic);
    EXPECT_EQ(after.moment_inverse[i], before.moment_inverse[i]);
    if (after.quadratic_row[i] == Neighborhoods::kNoQuadratic) continue;
    EXPECT_EQ(after.quadratic[after.quadratic_row[i]], before.quadratic[before.quadratic_row[i]]);
    ++rows;
  }
  EXPECT_GT(rows, 0u);

  Mat3 a;
  a << 0.3, -0.1, 0.05, 0.2, -0.25, 0.1, -0.07, 0.15, 0.4;
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = p.rest[i] + a * p.rest[i];
  double worst = 0;
  for (const Mat3& f : sim.deformation_gradients())
    worst = std::max(worst, (f - Mat3::Identity() - a).norm() / a.norm());
  EXPECT_LE(worst, 1e-10);
}

}  // namespace
}  // namespace pba
