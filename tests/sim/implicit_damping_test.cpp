// The warm-started damping solve (sim/implicit_damping.h) against the cold one it replaced and
// a tightly converged reference: same energy decay of a vibrating, spinning box, fewer
// iterations, and momentum and angular momentum kept to round-off.
#include "sim/implicit_damping.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

struct DampedRun {
  std::vector<double> energy;  // kinetic + internal at the start and after each block of steps
  double vibration0 = 0;       // kinetic energy of the initial bending velocity alone
  std::size_t iterations = 0;
  Vec3 momentum0, momentum, angular0, angular;
};

using test::angular_momentum;
using test::momentum;

// A 7 x 5 x 4 box (hourglass control on, like every render job, unless `hourglass` is 0)
// vibrating in its bending mode while it spins and drifts; symplectic Euler with the damping
// solve after the kick, as Simulator::step does.
double total_energy(const Phyxels& p, const InternalForces& forces) {
  double kinetic = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    kinetic += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
  return kinetic + forces.energy(p).total();
}

DampedRun vibrate(double tolerance, bool warm_start, double hourglass = 0.1) {
  BodySetup b = test::lattice_box(7, 5, 4, 0.02, 0.2);
  b.material.volume_stiffness = 1e5;
  b.material.damping = 0.001;
  b.material.hourglass = hourglass;
  const Vec3 omega(0.3, 2.0, 0.5);
  const double mass = b.material.density * b.solid_volume / static_cast<double>(b.rest.size());
  DampedRun run;
  for (const Vec3& x : b.rest) {
    const Vec3 bend(0, 0.4 * std::sin(x.x() / 0.14 * 3.14159), 0);
    run.vibration0 += 0.5 * mass * bend.squaredNorm();
    b.velocity.push_back(bend + omega.cross(x) + Vec3(0.1, 0, 0));
  }
  const MaterialParams material = b.material;
  Simulator sim(test::single_body(b));  // rest state and step only; it is not stepped
  Phyxels& p = sim.mutable_phyxels();
  const MaterialTable table{material};
  InternalForces forces(p, sim.neighborhoods(), table);
  ImplicitDamping damping(p, tolerance, 1000, warm_start);
  const double dt = sim.time_step();
  run.momentum0 = momentum(p);
  run.angular0 = angular_momentum(p);
  run.energy.push_back(total_energy(p, forces));
  for (int block = 0; block < 8; ++block) {
    for (int k = 0; k < 40; ++k) {
      forces.compute(p, p.force);
      for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] += dt * p.force[i] / p.mass[i];
      run.iterations += damping.apply(forces, p, dt, p.velocity).iterations;
      for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += dt * p.velocity[i];
    }
    run.energy.push_back(total_energy(p, forces));
  }
  run.momentum = momentum(p);
  run.angular = angular_momentum(p);
  return run;
}

TEST(ImplicitDamping, WarmStartKeepsTheEnergyDecayOfTheColdSolve) {
  const DampedRun reference = vibrate(1e-10, false);
  const DampedRun cold = vibrate(1e-2, false);
  const DampedRun warm = vibrate(1e-2, true);
  // Energy dissipated since the start; the vibration loses a sizeable part of its energy over the
  // run (the rigid spin and drift keep theirs), so there is something to compare.
  const auto lost = [](const DampedRun& r, std::size_t k) { return r.energy[0] - r.energy[k]; };
  const std::size_t last = reference.energy.size() - 1;
  ASSERT_GT(lost(reference, last), 0.1 * reference.vibration0);
  double worst_cold = 0, worst_warm = 0;
  for (std::size_t k = 1; k <= last; ++k) {
    const double ref = lost(reference, k);
    worst_cold = std::max(worst_cold, std::abs(lost(cold, k) - ref) / ref);
    worst_warm = std::max(worst_warm, std::abs(lost(warm, k) - ref) / ref);
  }
  // Both stop with the residual at 1% of the correction; the dissipated energy then differs
  // from the converged solve's by well under 1% (measured: docs/performance.md).
  EXPECT_LT(worst_cold, 0.01);
  EXPECT_LT(worst_warm, 0.01);
  EXPECT_LT(warm.iterations, 0.8 * cold.iterations);
  std::printf(
      "dissipated %.0f%% of the vibration; relative difference from the converged "
      "solve: cold %.2e, warm %.2e; CG iterations: converged %zu, cold %zu, warm %zu\n",
      100 * lost(reference, last) / reference.vibration0, worst_cold, worst_warm,
      reference.iterations, cold.iterations, warm.iterations);
}

// Without hourglass control the viscous forces carry no net torque (hourglass damping does: it
// resists a rigid rotation of a body whose bonds are off the affine fit), so the solve must
// keep angular momentum; the warm start's rigid part is removed for that.
TEST(ImplicitDamping, WarmStartKeepsMomentumAndAngularMomentum) {
  const DampedRun warm = vibrate(ImplicitDamping::kTolerance, true, 0.0);
  EXPECT_LT((warm.momentum - warm.momentum0).norm(), 1e-12 * warm.momentum0.norm());
  EXPECT_LT((warm.angular - warm.angular0).norm(), 1e-10 * warm.angular0.norm());
  std::printf("relative change: momentum %.2e, angular momentum %.2e\n",
              (warm.momentum - warm.momentum0).norm() / warm.momentum0.norm(),
              (warm.angular - warm.angular0).norm() / warm.angular0.norm());
}

}  // namespace
}  // namespace pba
