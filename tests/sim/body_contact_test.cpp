// Contact between bodies: two cubes thrown at each other bounce apart without passing through,
// and total momentum is conserved through the collision (no ground, no gravity).
#include "sim/body_contact.h"

#include <gtest/gtest.h>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

TEST(BodyContact, CollidingCubesDoNotInterpenetrateAndConserveMomentum) {
  const double a = 0.02;
  BodySetup left = test::lattice_box(5, 5, 5, a, 0.1, 1);
  BodySetup right = test::lattice_box(5, 5, 5, a, 0.1, 2);
  left.name = "left";
  right.name = "right";
  for (auto* b : {&left, &right}) {
    b->material.young = 5e4;
    b->material.damping = 0.0;
  }
  for (Vec3& x : right.rest) x += Vec3(0.12, 0.03, 0.0);  // 2 cm gap, offset in y
  for (std::size_t i = 0; i < left.rest.size(); ++i) left.velocity.emplace_back(1.0, 0, 0);
  for (std::size_t i = 0; i < right.rest.size(); ++i) right.velocity.emplace_back(-0.5, 0, 0);
  SimulationSetup s;
  s.gravity = Vec3::Zero();
  s.bodies = {left, right};
  Simulator sim(s);
  const Phyxels& p = sim.phyxels();
  auto momentum = [&] {
    Vec3 m = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) m += p.mass[i] * p.velocity[i];
    return m;
  };
  const Vec3 p0 = momentum();
  double min_gap = INFINITY;
  for (int k = 1; k <= 60; ++k) {
    sim.advance_to(0.005 * k);
    // Closest pair of phyxels across the bodies, against the contact distance (one spacing).
    for (std::size_t i = 0; i < 125; ++i)
      for (std::size_t j = 125; j < p.size(); ++j)
        min_gap = std::min(min_gap, (p.position[i] - p.position[j]).norm());
  }
  EXPECT_LT((momentum() - p0).norm(), 1e-9 * p0.norm());
  // Stated tolerance: phyxels of different bodies never come closer than half a spacing.
  EXPECT_GT(min_gap, 0.5 * a);
  // They met and separated: the left cube now moves slower than it started.
  double vx = 0;
  for (std::size_t i = 0; i < 125; ++i) vx += p.velocity[i].x() / 125;
  EXPECT_LT(vx, 0.5);
}

}  // namespace
}  // namespace pba
