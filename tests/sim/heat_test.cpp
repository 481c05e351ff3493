// Heat diffusion: conservation of heat energy in an insulated body, the linear steady profile
// of a bar held at two temperatures, and no heat stage for an elastic-only job.
#include "sim/heat.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

BodySetup thermal_box(int nx, int ny, int nz, double a, double conductivity, double jitter = 0.2) {
  BodySetup b = test::lattice_box(nx, ny, nz, a, jitter);
  b.thermal = ThermalParams{conductivity, 1000.0, 300.0};
  return b;
}

TEST(Heat, InsulatedBodyConservesHeatEnergy) {
  BodySetup b = thermal_box(6, 6, 6, 0.02, 5000.0);
  for (const Vec3& x : b.rest) b.velocity.emplace_back(0.3 * x.y(), -0.3 * x.x(), 0.1);
  SimulationSetup s = test::single_body(b);
  s.air_heat_transfer = 0;  // insulated: no air, no hot colliders
  Simulator sim(s);
  ASSERT_NE(sim.heat(), nullptr);
  ASSERT_EQ(sim.fluid(), nullptr);  // heats, never melts
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i) p.temperature[i] = p.rest[i].x() < 0.06 ? 400 : 300;
  const double e0 = sim.heat()->heat_energy(p);
  sim.advance_to(0.5);
  const double e1 = sim.heat()->heat_energy(p);
  EXPECT_NEAR(e1, e0, 1e-12 * e0);
  // Heat has actually moved: the hot half cooled and the cold half warmed.
  double hot = 0, cold = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    (p.rest[i].x() < 0.06 ? hot : cold) += p.temperature[i];
  EXPECT_LT(hot / 108, 390);
  EXPECT_GT(cold / 108, 310);
}

// Steady state of a bar whose two end layers (two phyxels deep, so the SPH support of the
// interior is full) are held at 300 K and 400 K: T is linear in x between the held layers.
TEST(Heat, BarWithHeldEndsConvergesToLinearProfile) {
  const double a = 0.01, length = 24 * a;
  BodySetup b = thermal_box(24, 3, 3, a, 1.0, 0.1);  // the jitter of the scene sampler
  b.material.density = 1000;                         // alpha = k / (rho c) = 1e-6 m^2/s per unit k
  Simulator sim(test::single_body(b));
  Phyxels p = sim.phyxels();
  SphNeighbors nb(p);
  SimulationSetup s = sim.setup();
  s.air_heat_transfer = 0;
  std::vector<double> radius(p.size(), 0.5 * a);
  Heat heat(p, sim.neighborhoods(), s, radius);
  // Heat capacity 1000 J/(kg K), k = 1: alpha = 1e-6, L^2 / alpha = 57600 s; 10 time constants
  // L^2 / (pi^2 alpha) are ~58000 s.
  std::vector<int> held(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.rest[i].x() < 2 * a) held[i] = 1;
    if (p.rest[i].x() > length - 2 * a) held[i] = 2;
  }
  auto hold = [&] {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (held[i]) p.temperature[i] = held[i] == 1 ? 300.0 : 400.0;
  };
  hold();
  // Steps of 10 s are single substeps here, so the held layers are reset after every one.
  for (int k = 0; k < 6000; ++k) {
    heat.diffuse(p, nb, 10.0);
    hold();
  }
  // Least-squares line T = c0 + c1 x over the free phyxels.
  double sx = 0, st = 0, sxx = 0, sxt = 0;
  int m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (held[i]) continue;
    const double x = p.rest[i].x(), t = p.temperature[i];
    sx += x, st += t, sxx += x * x, sxt += x * t, ++m;
  }
  const double c1 = (m * sxt - sx * st) / (m * sxx - sx * sx), c0 = (st - c1 * sx) / m;
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!held[i]) worst = std::max(worst, std::abs(p.temperature[i] - (c0 + c1 * p.rest[i].x())));
  RecordProperty("worst_residual_K", std::to_string(worst));
  EXPECT_LT(worst, 1.0) << "max deviation from the best line (K, of 100 K)";
  // The line meets the held temperatures inside the held layers.
  const double x300 = (300 - c0) / c1, x400 = (400 - c0) / c1;
  EXPECT_GT(x300, 0.0);
  EXPECT_LT(x300, 2 * a);
  EXPECT_GT(x400, length - 2 * a);
  EXPECT_LT(x400, length);
}

TEST(Heat, ElasticOnlyJobHasNoHeatOrFluidStage) {
  Simulator sim(test::single_body(test::lattice_box(4, 4, 4, 0.02, 0.2), Vec3(0, -9.81, 0)));
  EXPECT_EQ(sim.heat(), nullptr);
  EXPECT_EQ(sim.fluid(), nullptr);
  EXPECT_EQ(sim.sph_neighbors(), nullptr);
  EXPECT_TRUE(sim.phyxels().temperature.empty());
  EXPECT_TRUE(sim.phyxels().stiffness_scale.empty());
  sim.advance_to(0.05);
  for (const char* stage : {"heat", "fluid", "sph_neighbors"})
    EXPECT_EQ(sim.stage_seconds().count(stage), 0u) << stage;
}

}  // namespace
}  // namespace pba
