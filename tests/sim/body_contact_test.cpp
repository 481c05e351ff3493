// Contact between bodies: two cubes thrown at each other bounce apart without passing through,
// and total momentum is conserved through the collision (no ground, no gravity).
#include "sim/body_contact.h"

#include <gtest/gtest.h>
#include <omp.h>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

// Two n-cubed lattice cubes of 2 cm spacing, bodies "left" and "right", of a soft undamped
// material, the right one moved by `offset`.
void two_cubes(int n, const Vec3& offset, BodySetup& left, BodySetup& right) {
  left = test::lattice_box(n, n, n, 0.02, 0.1, 1);
  right = test::lattice_box(n, n, n, 0.02, 0.1, 2);
  left.name = "left";
  right.name = "right";
  for (auto* b : {&left, &right}) {
    b->material.young = 5e4;
    b->material.damping = 0.0;
  }
  for (Vec3& x : right.rest) x += offset;
}

TEST(BodyContact, CollidingCubesDoNotInterpenetrateAndConserveMomentum) {
  const double a = 0.02;
  BodySetup left, right;
  two_cubes(5, Vec3(0.12, 0.03, 0.0), left, right);  // 2 cm gap, offset in y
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

namespace pba {
namespace {

// A U-shaped body (two prongs joined at one end) whose prongs are thrown at each other, like
// tweezers closing. The prongs are not rest neighbours, so only self-contact keeps them apart.
struct Tweezers {
  BodySetup body;
  std::vector<std::size_t> lower, upper;  // tip phyxels of each prong
};

Tweezers tweezers(bool plastic) {
  const double a = 0.01;
  Tweezers t;
  BodySetup& b = t.body;
  b.name = "tweezers";
  b.material.damping = 0;  // undamped unless the test sets damping
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 3; ++k) {
        if (i < 8 && j >= 2 && j < 5) continue;  // the slot between the prongs
        if (i < 5 && j < 2) t.lower.push_back(b.rest.size());
        if (i < 5 && j >= 5) t.upper.push_back(b.rest.size());
        b.rest.emplace_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
        const double closing = i < 8 ? 0.8 * (8 - i) / 8.0 : 0.0;
        b.velocity.emplace_back(0, j < 2 ? closing : j >= 5 ? -closing : 0.0, 0);
      }
  b.solid_volume = b.rest.size() * a * a * a;
  b.material.young = 2e4;
  b.material.damping = 0.002;
  if (plastic) b.material.plasticity = {0.05, 10.0, 0.3, 0.0};
  return t;
}

// Closest approach of the two prongs' tips over the run, and the largest momentum drift.
std::pair<double, double> close_tweezers(bool plastic) {
  Tweezers t = tweezers(plastic);
  Simulator sim(test::single_body(t.body));
  const Phyxels& p = sim.phyxels();
  double closest = INFINITY, drift = 0;
  for (int k = 1; k <= 40; ++k) {
    sim.advance_to(0.002 * k);
    Vec3 m = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) m += p.mass[i] * p.velocity[i];
    drift = std::max(drift, m.norm());
    for (std::size_t i : t.lower)
      for (std::size_t j : t.upper)
        closest = std::min(closest, (p.position[i] - p.position[j]).norm());
  }
  return {closest, drift};
}

TEST(SelfContact, ClosingTweezersDoNotPassThroughThemselves) {
  const double a = 0.01;
  const auto [closest, drift] = close_tweezers(true);
  // Stated depth: tips of the two prongs never come closer than half a spacing.
  EXPECT_GT(closest, 0.5 * a);
  // Momentum starts at zero (symmetric throw) and stays there up to round-off.
  EXPECT_LT(drift, 1e-14);
  // Control: an elastic body has no self-contact, and its prongs pass into each other.
  EXPECT_LT(close_tweezers(false).first, 0.3 * a);
}

// The Verlet candidate lists miss no pair: at every substep of the tweezers closing (self-
// contact) the forces of the persistent contact stage, which rebuilds its lists only after
// half a skin of motion, equal bit for bit those of a fresh stage built at that instant.
// Rebuilds are rare (the lists skip rest neighbours, so they are short), and the result is the
// same for one and two threads.
std::vector<Vec3> tweezers_with_lists(int threads, double end, std::size_t* rebuilds,
                                      std::size_t* steps, std::size_t* touching = nullptr) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  Simulator sim(test::single_body(tweezers(true).body));
  const Phyxels& p = sim.phyxels();
  BodyContact persistent(p, sim.neighborhoods(), 0.5, {1});
  const double dt = sim.time_step();
  std::size_t n = 0;
  for (; sim.time() < end; ++n) {
    if (threads > 1) {  // the comparison runs on one thread; here only the result counts
      sim.step(dt);
      continue;
    }
    std::vector<Vec3> a(p.size(), Vec3::Zero()), b(p.size(), Vec3::Zero());
    persistent.add_forces(p, dt, a);
    BodyContact fresh(p, sim.neighborhoods(), 0.5, {1});
    fresh.add_forces(p, dt, b);
    bool touch = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      touch |= a[i] != Vec3::Zero();
      for (int c = 0; c < 3; ++c) EXPECT_EQ(a[i][c], b[i][c]) << "phyxel " << i << " step " << n;
    }
    if (touching) *touching += touch;
    sim.step(dt);
  }
  omp_set_num_threads(before);
  if (rebuilds) *rebuilds = persistent.rebuilds();
  if (steps) *steps = n;
  return sim.phyxels().position;
}

TEST(SelfContact, VerletListsMissNoPairAndDoNotDependOnThreads) {
  std::size_t rebuilds = 0, steps = 0, touching = 0;
  tweezers_with_lists(1, 0.06, &rebuilds, &steps, &touching);
  EXPECT_GT(touching, steps / 4) << "the prongs touched";
  EXPECT_LT(rebuilds, steps / 4) << rebuilds << " rebuilds in " << steps << " steps";
  // Short (two-thread barriers are slow on a loaded machine), but with the prongs in contact.
  const std::vector<Vec3> one = tweezers_with_lists(1, 0.04, nullptr, nullptr);
  const std::vector<Vec3> two = tweezers_with_lists(2, 0.04, nullptr, nullptr);
  for (std::size_t i = 0; i < one.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(one[i][c], two[i][c]) << "phyxel " << i;
}

}  // namespace
}  // namespace pba

namespace pba {
namespace {

// Two cubes of different bodies (no self-contact) drift together at 2 m/s, so every phyxel
// moves several skins between lists, while one closes on the other at 1 m/s: the persistent
// stage, whose lists ignore the common motion and hold only the phyxels near the other cube's
// box, gives bit for bit the forces of a fresh stage built at that instant from every phyxel
// (self-contact on: every phyxel goes into its hash, and the cubes' same-body pairs within reach
// are rest neighbours, which it skips), and rebuilds far less often than once per substep (the
// common motion alone would need a rebuild every other substep).
TEST(BodyContact, ListsOfDriftingBodiesMissNoPair) {
  BodySetup left, right;
  two_cubes(4, Vec3(0.09, 0.02, 0.0), left, right);  // 1 cm gap
  for (std::size_t i = 0; i < left.rest.size(); ++i) left.velocity.emplace_back(3.0, 2.0, 0);
  for (std::size_t i = 0; i < right.rest.size(); ++i) right.velocity.emplace_back(2.0, 2.0, 0);
  SimulationSetup s;
  s.gravity = Vec3::Zero();
  s.bodies = {left, right};
  Simulator sim(s);
  const Phyxels& p = sim.phyxels();
  BodyContact persistent(p, sim.neighborhoods(), 0.5);
  const double dt = sim.time_step();
  std::size_t steps = 0, touching = 0;
  for (; sim.time() < 0.06; ++steps) {
    std::vector<Vec3> f(p.size(), Vec3::Zero()), g(p.size(), Vec3::Zero());
    persistent.add_forces(p, dt, f);
    BodyContact fresh(p, sim.neighborhoods(), 0.5, {1, 1});
    fresh.add_forces(p, dt, g);
    bool touch = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      touch |= f[i] != Vec3::Zero();
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(f[i][c], g[i][c]) << "phyxel " << i << " step " << steps;
    }
    touching += touch;
    sim.step(dt);
  }
  EXPECT_GT(touching, steps / 4) << "the cubes touched";
  EXPECT_LT(persistent.rebuilds(), steps / 4) << persistent.rebuilds() << " in " << steps;
}

}  // namespace
}  // namespace pba
