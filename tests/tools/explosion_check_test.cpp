// The stress suite's explosion check can fail, and does not fail on a body that only spends
// its stored energy: a cube squashed to 20 % height and released jumps about 1.6 m into the
// air, which the old check (every phyxel within reach of its start speed) called an explosion.
#include "tools/explosion_check.h"

#include <gtest/gtest.h>

#include "tools/stress_cases.h"

namespace pba {
namespace {

// The suite's "squashed to 20% height, volume_stiffness = E" case (tools/stress_cases.cpp),
// neo-Hookean: a 6^3 cube of E = 1e5 on the ground, squashed to a fifth of its height.
StressCase squashed_cube() {
  BodySetup b = stress::cube(1e5, 0.3);
  b.material.volume_stiffness = b.material.young;
  b.material.model = ElasticModel::NeoHookean;
  StressCase c = stress::make_case("squash", "squashed", stress::on_ground(b));
  c.setup.cfl = c.step_factor;
  c.start = b.rest;
  for (Vec3& x : c.start) x.y() = stress::kSpacing + (x.y() - stress::kSpacing) * 0.2;
  return c;
}

TEST(ExplosionCheck, ASquashedCubeJumpingOnItsStoredEnergyIsNoExplosion) {
  const StressCase c = squashed_cube();
  Simulator sim(c.setup);
  sim.mutable_phyxels().position = c.start;
  const ExplosionCheck check(sim);
  const double y0 = sim.phyxels().position[0].y();
  for (int frame = 1; frame <= 8; ++frame) {
    sim.advance_to(0.03 * frame);
    EXPECT_EQ(check.check(sim), "") << "frame " << frame;
  }
  EXPECT_GT(sim.phyxels().position[0].y() - y0, 0.5);  // it did jump
  EXPECT_LE(sim.energy().total(), check.start_energy());
}

TEST(ExplosionCheck, APhyxelFlungOffTheBodyIsAnExplosion) {
  const StressCase c = squashed_cube();
  Simulator sim(c.setup);
  const ExplosionCheck check(sim);
  sim.mutable_phyxels().position[7].x() += 2.0;
  const std::string bad = check.check(sim);
  EXPECT_NE(bad.find("phyxel 7"), std::string::npos) << bad;
  EXPECT_NE(bad.find("from the body's centre"), std::string::npos) << bad;
}

TEST(ExplosionCheck, ACentreFasterThanItsEnergyAllowsIsAnExplosion) {
  const StressCase c = squashed_cube();
  Simulator sim(c.setup);  // at rest: only the weight's fall to the ground to spend
  const ExplosionCheck check(sim);
  sim.advance_to(0.01);
  EXPECT_EQ(check.check(sim), "");
  for (Vec3& x : sim.mutable_phyxels().position) x.x() += 0.5;  // 50 m/s sideways
  const std::string bad = check.check(sim);
  EXPECT_NE(bad.find("centre of mass moved"), std::string::npos) << bad;
}

TEST(ExplosionCheck, EnergyGrowthIsAnExplosion) {
  const StressCase c = squashed_cube();
  Simulator sim(c.setup);
  const ExplosionCheck check(sim);
  for (Vec3& v : sim.mutable_phyxels().velocity) v = Vec3(0, 0, 20);  // kinetic energy from nowhere
  const std::string bad = check.check(sim);
  EXPECT_NE(bad.find("energy grew"), std::string::npos) << bad;
}

}  // namespace
}  // namespace pba
