// Dynamics: free fall, spin, energy behaviour, inversion recovery, sheets, determinism.
#include "sim/simulator.h"

#include <gtest/gtest.h>
#include <omp.h>

#include "test_bodies.h"
#include "util/error.h"

namespace pba {
namespace {

using test::angular_momentum;
using test::momentum;
Vec3 centre_of_mass(const Phyxels& p) {
  Vec3 s = Vec3::Zero();
  double m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.position[i], m += p.mass[i];
  return s / m;
}

TEST(Simulator, MassEqualsDensityTimesVolume) {
  BodySetup b = test::lattice_box(5, 4, 3, 0.1, 0.2);
  Simulator sim(test::single_body(b));
  double m = 0;
  for (double mi : sim.phyxels().mass) m += mi;
  EXPECT_NEAR(m, 1000 * 0.5 * 0.4 * 0.3, 1e-9);
}

// The bodies' per-phyxel arrays live once, in the phyxels (a 1M-phyxel set-up held them twice),
// with no slack in their capacity; the setup keeps the rest (names, materials).
TEST(Simulator, BodyArraysAreHeldOnceWithoutSlack) {
  BodySetup b = test::lattice_box(5, 4, 3, 0.01, 0.1);
  b.velocity.assign(b.rest.size(), Vec3(0.1, 0, 0));
  const std::vector<Vec3> rest = b.rest;
  const Simulator sim(test::single_body(b));
  const BodySetup& kept = sim.setup().bodies.at(0);
  EXPECT_EQ(kept.name, b.name);
  EXPECT_EQ(kept.material.young, b.material.young);
  EXPECT_EQ(kept.rest.capacity() + kept.velocity.capacity() + kept.volume.capacity(), 0u);
  EXPECT_EQ(sim.phyxels().rest, rest);
  EXPECT_EQ(sim.phyxels().rest.capacity(), rest.size());
  EXPECT_EQ(sim.phyxels().velocity.capacity(), rest.size());
}

TEST(Simulator, FreeFallAcceleratesAtGravity) {
  BodySetup b = test::lattice_box(4, 4, 4, 0.1, 0.2);
  b.material.damping = 0.01;  // damping must not slow rigid motion
  Simulator sim(test::single_body(b, Vec3(0, -9.81, 0)));
  const Vec3 c0 = centre_of_mass(sim.phyxels());
  const double t = 0.3;
  sim.advance_to(t);
  const Vec3 c1 = centre_of_mass(sim.phyxels());
  // Symplectic Euler: x_n = x_0 + g dt^2 n(n+1)/2, i.e. g t^2 / 2 + g t dt / 2.
  const double h = t / sim.substeps();
  const double expect = -0.5 * 9.81 * t * t - 0.5 * 9.81 * t * h;
  EXPECT_NEAR(c1.y() - c0.y(), expect, 1e-9);
  EXPECT_NEAR(momentum(sim.phyxels()).y() / (1000 * 0.064), -9.81 * t, 1e-9);
  EXPECT_LT(sim.energy().internal.total(), 1e-12);
}

TEST(Simulator, SpinningBodyKeepsAngularMomentum) {
  BodySetup b = test::lattice_box(5, 4, 3, 0.1, 0.2);
  b.material.damping = 0.005;
  b.material.volume_stiffness = 1e5;
  const Vec3 omega(0.5, 3.0, 1.0);
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : b.rest) c += x / b.rest.size();
  for (const Vec3& x : b.rest) b.velocity.push_back(omega.cross(x - c) + Vec3(0.2, 0, 0));
  Simulator sim(test::single_body(b));
  const Vec3 l0 = angular_momentum(sim.phyxels());
  const Vec3 p0 = momentum(sim.phyxels());
  sim.advance_to(1.0);
  EXPECT_LT((angular_momentum(sim.phyxels()) - l0).norm(), 1e-8 * l0.norm());
  EXPECT_LT((momentum(sim.phyxels()) - p0).norm(), 1e-10 * p0.norm());
}

TEST(Simulator, UndampedVibrationEnergyStaysBounded) {
  BodySetup b = test::lattice_box(8, 3, 3, 0.05, 0.2);
  b.material.young = 2e5;
  for (const Vec3& x : b.rest) b.velocity.emplace_back(0, 0.3 * std::sin(3.14159 * x.x() / 0.4), 0);
  Simulator sim(test::single_body(b));
  const double e0 = sim.energy().total();
  // Lowest free-free bending period of this bar is ~0.06 s; 1.2 s covers >= 10 periods.
  double lo = e0, hi = e0;
  for (int k = 1; k <= 120; ++k) {
    sim.advance_to(0.01 * k);
    const double e = sim.energy().total();
    lo = std::min(lo, e);
    hi = std::max(hi, e);
  }
  EXPECT_LT((hi - lo) / e0, 0.02) << "energy drift over >= 10 periods";
}

TEST(Simulator, SquashedBodyRecoversItsVolume) {
  BodySetup b = test::lattice_box(5, 5, 5, 0.04, 0.1);
  b.material.young = 1e5;
  b.material.volume_stiffness = 2e5;
  b.material.damping = 0.02;
  // Squash flat through itself: y -> -0.2 y inverts every phyxel.
  Simulator sim(test::single_body(b));
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i)
    p.position[i] = Vec3(p.rest[i].x(), 0.1 - 0.2 * p.rest[i].y(), p.rest[i].z());
  sim.advance_to(1.0);
  double mean_det = 0, min_det = 1e9;
  for (const Mat3& f : sim.deformation_gradients()) {
    mean_det += f.determinant() / p.size();
    min_det = std::min(min_det, f.determinant());
  }
  EXPECT_NEAR(mean_det, 1.0, 0.05);
  EXPECT_GT(min_det, 0.5);
}

TEST(Simulator, OnePhyxelThickSheetRunsWithoutNan) {
  BodySetup b = test::lattice_box(8, 1, 8, 0.05, 0.0);
  b.material.damping = 0.01;
  Simulator sim(test::single_body(b, Vec3(0, -9.81, 0)));
  EXPECT_EQ(sim.rest_report().regularized, sim.phyxels().size());
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = Vec3(0, 0.5 * p.rest[i].x(), 0);
  EXPECT_NO_THROW(sim.advance_to(0.3));
  for (const Vec3& x : sim.phyxels().position) ASSERT_TRUE(x.allFinite());
}

TEST(Simulator, WatchdogNamesTheBadPhyxel) {
  BodySetup b = test::lattice_box(3, 3, 3, 0.1, 0.2);
  Simulator sim(test::single_body(b));
  sim.mutable_phyxels().velocity[13].x() = std::nan("");
  try {
    sim.step(1e-4);
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("phyxel 13"), std::string::npos) << e.what();
  }
}

TEST(Simulator, UserStepLargerThanCflIsSubdivided) {
  BodySetup b = test::lattice_box(3, 3, 3, 0.1, 0.2);
  SimulationSetup s = test::single_body(b);
  s.time_step = 1.0;
  Simulator sim(s);
  EXPECT_EQ(sim.time_step(), sim.cfl_time_step());
  EXPECT_LT(sim.time_step(), 0.01);
}

std::vector<Vec3> run_with_threads(int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  BodySetup b = test::lattice_box(10, 4, 4, 0.05, 0.25);
  b.material.damping = 0.01;
  b.material.volume_stiffness = 1e5;
  b.material.hourglass = 0.1;
  for (const Vec3& x : b.rest) b.velocity.emplace_back(0, 0.5 * x.x(), -0.2 * x.y());
  SimulationSetup s = test::single_body(b, Vec3(0, -9.81, 0));
  Collider ground;
  ground.point = Vec3(0, 0.02, 0);
  s.colliders.push_back(ground);
  Simulator sim(s);
  sim.advance_to(0.2);
  omp_set_num_threads(before);
  return sim.phyxels().position;
}

TEST(Simulator, BitIdenticalForOneAndTwoThreads) {
  const std::vector<Vec3> a = run_with_threads(1), b = run_with_threads(2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a[i][c], b[i][c]) << "phyxel " << i;
}

}  // namespace
}  // namespace pba
