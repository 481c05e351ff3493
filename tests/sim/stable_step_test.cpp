// The set-up's stable-step estimate (sim/stable_step.h: 24 shifted power iterations at rest)
// against the same power iteration run to convergence. A Rayleigh quotient never exceeds
// omega_max^2, so the estimate can only err long; it must stay within 0.5 % of the converged
// omega_max, which the CFL factor (0.5 by default, 0.9 in the quasi-static tests) leaves free.
// Ten unshifted iterations miss it by 2-5 % on these bodies, so the test can fail.
#include <gtest/gtest.h>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

// Converged omega_max: at rest nothing moves (zero force, zero velocity, no gravity), and every
// advance_to re-measures from the last iterate (4 iterations each).
double converged_omega(Simulator& sim) {
  for (int k = 1; k <= 100; ++k) sim.advance_to(k * 1e-6);
  return sim.omega_max();
}

void expect_close_from_below(SimulationSetup s, const char* what) {
  Simulator sim(std::move(s));
  const double first = sim.omega_max();
  const double converged = converged_omega(sim);
  EXPECT_LE(first, converged * (1 + 1e-6)) << what;
  EXPECT_GE(first, 0.995 * converged) << what << ": " << first << " of " << converged;
}

TEST(StableStep, SetUpEstimateIsWithinHalfAPercentOfTheConvergedOne) {
  BodySetup box = test::lattice_box(10, 8, 6, 0.01, 0.2);
  box.material.volume_stiffness = 1e5;
  box.material.hourglass = 0.1;
  expect_close_from_below(test::single_body(box), "jittered box, volume term, hourglass");

  // A plate three phyxels thick: second-order and regularised rows.
  expect_close_from_below(test::single_body(test::lattice_box(14, 14, 3, 0.01, 0.1, 2)), "plate");

  // One end pinned: the pinned phyxels stay out of the iteration.
  BodySetup bar = test::lattice_box(16, 4, 4, 0.01, 0.1, 3);
  bar.pinned.assign(bar.rest.size(), 0);
  for (std::size_t i = 0; i < bar.rest.size(); ++i) bar.pinned[i] = bar.rest[i].x() < 0.02;
  expect_close_from_below(test::single_body(bar), "bar pinned at one end");
}

}  // namespace
}  // namespace pba
