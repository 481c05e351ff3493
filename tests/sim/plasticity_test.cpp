// Strain-state plasticity (sim/plasticity.h): permanent set beyond yield, full recovery below
// it, the max bound at every step, convergence in the time step, and stages built only when a
// body is plastic.
#include "sim/plasticity.h"

#include <gtest/gtest.h>

#include "sim/continuum.h"
#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

constexpr double kSpacing = 0.01;
constexpr int kLength = 10, kWidth = 3;

// A bar along x, stretched by an initial velocity field v_x = v0 (x - centre) / half-length:
// no gravity, no ground; strain-rate damping settles it.
BodySetup stretched_bar(double v0, bool plastic, double max = 0.5) {
  BodySetup b = test::lattice_box(kLength, kWidth, kWidth, kSpacing, 0.1, 3);
  b.material.young = 2e4;
  b.material.damping = 0.005;
  if (plastic) b.material.plasticity = {0.01, 40.0, max, 0.0};
  const double half = 0.5 * kLength * kSpacing;
  for (const Vec3& x : b.rest) b.velocity.emplace_back(v0 * (x.x() - half) / half, 0, 0);
  return b;
}

// Mean x of the last slab minus that of the first (rest positions decide the slabs).
double bar_length(const Simulator& sim) {
  const Phyxels& p = sim.phyxels();
  double lo = 0, hi = 0;
  int nlo = 0, nhi = 0;
  const std::vector<Vec3>& origin =
      sim.reference_update() ? sim.reference_update()->origin() : p.rest;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (origin[i].x() < kSpacing) lo += p.position[i].x(), ++nlo;
    if (origin[i].x() > (kLength - 1) * kSpacing) hi += p.position[i].x(), ++nhi;
  }
  return hi / nhi - lo / nlo;
}

double rest_length(const Simulator& sim) {
  const Phyxels& p = sim.phyxels();
  double lo = 0, hi = 0;
  int nlo = 0, nhi = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.rest[i].x() < kSpacing) lo += p.rest[i].x(), ++nlo;
    if (p.rest[i].x() > (kLength - 1) * kSpacing) hi += p.rest[i].x(), ++nhi;
  }
  return hi / nhi - lo / nlo;
}

TEST(Plasticity, FlowIsExactForAHeldStrainAndIndependentOfTheStep) {
  // Held strain: the deviatoric excess over yield decays as exp(-creep t), whatever the step.
  const Mat3 strain = green_strain(Vec3(1.1, 0.97, 0.97).asDiagonal().toDenseMatrix());
  const double yield = 0.01, creep = 30, t = 0.05;
  auto run = [&](int steps) {
    Mat3 ep = Mat3::Zero();
    for (int k = 0; k < steps; ++k) ep = Plasticity::flow(strain, ep, yield, creep, 1.0, t / steps);
    return ep;
  };
  const Mat3 a = run(10), b = run(1000);
  EXPECT_LT((a - b).norm(), 1e-12 * b.norm());
  const Mat3 e = strain - (strain.trace() / 3) * Mat3::Identity();
  const double excess = std::exp(-creep * t) * (e.norm() - yield);
  const Mat3 elastic = strain - b;
  const Mat3 dev = elastic - (elastic.trace() / 3) * Mat3::Identity();
  EXPECT_NEAR(dev.norm() - yield, excess, 1e-12);
  EXPECT_NEAR(b.trace(), 0.0, 1e-15);  // deviatoric: no plastic volume change
  // Below yield nothing flows; the clamp holds.
  EXPECT_EQ(Plasticity::flow(0.001 * Mat3::Identity(), Mat3::Zero(), yield, creep, 1.0, 1.0),
            Mat3::Zero());
  EXPECT_NEAR(Plasticity::flow(strain, Mat3::Zero(), 0, 1e3, 0.02, 1.0).norm(), 0.02, 1e-15);
}

TEST(Plasticity, BarStretchedBeyondYieldKeepsAPermanentSet) {
  Simulator sim(test::single_body(stretched_bar(1.5, true)));
  const double l0 = rest_length(sim);
  sim.advance_to(0.25);
  const double l = bar_length(sim);
  EXPECT_GT(l / l0 - 1, 0.02) << "length " << l << " rest " << l0;
  // Settled: it does not creep back.
  sim.advance_to(0.3);
  EXPECT_NEAR(bar_length(sim), l, 2e-3 * l0);
}

TEST(Plasticity, BarStretchedBelowYieldReturnsToItsRestShape) {
  Simulator sim(test::single_body(stretched_bar(0.03, true)));
  const double l0 = rest_length(sim);
  double longest = 0;
  for (int k = 1; k <= 25; ++k) {
    sim.advance_to(0.01 * k);
    longest = std::max(longest, bar_length(sim));
  }
  EXPECT_GT(longest / l0 - 1, 0.001);  // it was loaded
  EXPECT_LT(std::abs(bar_length(sim) / l0 - 1), 3e-4);
  double ep = 0;
  for (const Mat3& e : sim.phyxels().plastic_strain) ep = std::max(ep, e.norm());
  EXPECT_EQ(ep, 0.0);
}

TEST(Plasticity, PlasticStrainNeverExceedsMax) {
  const double max = 0.015;
  Simulator sim(test::single_body(stretched_bar(0.5, true, max)));
  const double dt = sim.time_step();
  double largest = 0;
  for (int k = 0; k < 200; ++k) {
    sim.step(dt);
    for (const Mat3& e : sim.phyxels().plastic_strain) largest = std::max(largest, e.norm());
    ASSERT_LE(largest, max * (1 + 1e-12)) << "step " << k;
  }
  EXPECT_GT(largest, 0.99 * max);  // the bound was reached, so it was tested
}

TEST(Plasticity, FinalShapeConvergesAsTheStepHalves) {
  auto run = [](double fraction) {
    SimulationSetup s = test::single_body(stretched_bar(1.5, true));
    Simulator probe(s);
    s.time_step = fraction * probe.time_step();
    Simulator sim(s);
    sim.advance_to(0.2);
    return std::make_pair(sim.phyxels().position, sim.phyxels().rest);
  };
  const auto [x1, rest] = run(1.0);
  const auto [x2, unused] = run(0.5);
  double diff = 0, deformation = 0;
  for (std::size_t i = 0; i < x1.size(); ++i) {
    diff = std::max(diff, (x1[i] - x2[i]).norm());
    deformation = std::max(deformation, (x2[i] - rest[i]).norm());
  }
  EXPECT_GT(deformation, 0.0015);
  EXPECT_LE(diff, 0.01 * deformation) << "diff " << diff << " deformation " << deformation;
}

TEST(Plasticity, StagesExistOnlyWhenNeeded) {
  auto names = [](const SimulationSetup& s) {
    const auto v = Simulator(s).stage_names();
    return std::set<std::string>(v.begin(), v.end());
  };
  const auto elastic = names(test::single_body(stretched_bar(0, false)));
  EXPECT_FALSE(elastic.count("plasticity"));
  EXPECT_FALSE(elastic.count("reference_update"));
  EXPECT_FALSE(elastic.count("contact"));
  Simulator elastic_sim(test::single_body(stretched_bar(0, false)));
  EXPECT_TRUE(elastic_sim.phyxels().plastic_strain.empty());
  EXPECT_EQ(elastic_sim.plasticity(), nullptr);
  EXPECT_EQ(elastic_sim.reference_update(), nullptr);

  const auto plastic = names(test::single_body(stretched_bar(0, true)));
  EXPECT_TRUE(plastic.count("plasticity"));
  EXPECT_TRUE(plastic.count("contact"));            // self-contact
  EXPECT_FALSE(plastic.count("reference_update"));  // no flow threshold
  BodySetup flowing = stretched_bar(0, true);
  flowing.material.plasticity->flow = 0.1;
  EXPECT_TRUE(names(test::single_body(flowing)).count("reference_update"));
}

}  // namespace
}  // namespace pba
