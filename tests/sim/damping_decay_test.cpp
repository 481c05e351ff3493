// The damping solve's stopping point against a tightly converged solve on the case the render
// jobs are made of: a cube squashed by 20 % (and widened by 10 %), released, ringing down under
// Kelvin-Voigt damping (0.0005 s, as bunny_drop and material_row) with hourglass control. Over
// its first second the energy must stay within 2 % (of the energy dissipated so far) of the
// converged solve's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/implicit_damping.h"
#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

struct Decay {
  std::vector<double> energy;  // at the start and every 0.01 s
  std::size_t iterations = 0, steps = 0;
};

double total_energy(const Phyxels& p, const InternalForces& forces) {
  double kinetic = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    kinetic += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
  return kinetic + forces.energy(p).total();
}

Decay squashed_cube(double tolerance, bool warm_start, bool extrapolate = true,
                    int max_iterations = 1000) {
  BodySetup b = test::lattice_box(6, 6, 6, 0.02, 0.2);
  b.material.volume_stiffness = 1e5;
  b.material.damping = 0.0005;
  b.material.hourglass = 0.1;
  const MaterialParams material = b.material;
  Simulator sim(test::single_body(b));  // rest state and time step only
  Phyxels& p = sim.mutable_phyxels();
  const Vec3 centre(0.06, 0.06, 0.06);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = p.rest[i] - centre;
    p.position[i] = centre + Vec3(1.1 * x.x(), 1.1 * x.y(), 0.8 * x.z());
    p.velocity[i].setZero();
  }
  const MaterialTable table{material};
  InternalForces forces(p, sim.neighborhoods(), table);
  ImplicitDamping damping(p, tolerance, max_iterations, warm_start, extrapolate);
  const double dt = sim.time_step();
  const int per_sample = static_cast<int>(std::ceil(0.01 / dt));
  Decay run;
  run.energy.push_back(total_energy(p, forces));
  for (int sample = 0; sample < 100; ++sample) {
    for (int k = 0; k < per_sample; ++k) {
      forces.compute(p, p.force);
      for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] += dt * p.force[i] / p.mass[i];
      run.iterations += damping.apply(forces, p, dt, p.velocity).iterations;
      for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += dt * p.velocity[i];
      ++run.steps;
    }
    run.energy.push_back(total_energy(p, forces));
  }
  return run;
}

// Worst |E(t) - E_ref(t)| over the samples, relative to the energy the reference lost by t.
double worst_relative(const Decay& run, const Decay& ref) {
  double worst = 0;
  for (std::size_t k = 1; k < ref.energy.size(); ++k)
    worst =
        std::max(worst, std::abs(run.energy[k] - ref.energy[k]) / (ref.energy[0] - ref.energy[k]));
  return worst;
}

// The default stopping point (ImplicitDamping::kTolerance, warm-started from the extrapolated
// correction, as Simulator::step runs it) against CG converged to 1e-10 from a cold start.
TEST(DampingDecay, SquashedCubeFirstSecondMatchesTheConvergedSolve) {
  const Decay ref = squashed_cube(1e-10, false);
  // Most of the energy goes in the first 0.1 s, so the samples there decide the comparison.
  ASSERT_LT(ref.energy[10], 0.1 * ref.energy[0]) << "the cube should ring down";
  const Decay run = squashed_cube(ImplicitDamping::kTolerance, true);
  const double worst = worst_relative(run, ref);
  EXPECT_LT(worst, 0.02);
  // The comparison can tell: a solve stopped after its first iteration is far off.
  const Decay one = squashed_cube(ImplicitDamping::kTolerance, false, false, 1);
  EXPECT_GT(worst_relative(one, ref), 0.02);
  std::printf(
      "energy at 0.1 s: %.3f of the start; worst difference from the converged solve: %.2e "
      "(one CG iteration: %.2e); CG iterations per step: %.2f (converged %.2f)\n",
      ref.energy[10] / ref.energy[0], worst, worst_relative(one, ref),
      double(run.iterations) / run.steps, double(ref.iterations) / ref.steps);
}

}  // namespace
}  // namespace pba
