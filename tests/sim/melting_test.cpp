// Melting: a block on a hot plate melts into a puddle (lower, wider, same volume, above the
// ground, same mass); the liquid forces conserve momentum; results do not depend on threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

constexpr double kSpacing = 0.01;

// A soft 8 x 6 x 8 block resting on a plate at y = 0 held at 400 K; it melts across
// [320, 330] K. Conductivity and contact conductance are far above wax so it melts in about a
// second of simulated time.
SimulationSetup block_on_hot_plate(int nx = 8, int ny = 6, double initial = 315.0) {
  BodySetup b = test::lattice_box(nx, ny, nx, kSpacing, 0.1);
  for (Vec3& x : b.rest) x.y() += 0.5 * kSpacing;  // centres one contact radius above the plate
  b.material.young = 2e4;
  b.material.poisson = 0.3;
  b.material.damping = 0.0;
  b.thermal = ThermalParams{300.0, 1000.0, initial};
  b.melting = MeltingParams{320.0, 330.0, 0.0, 1.0, 0.0};
  SimulationSetup s = test::single_body(b, Vec3(0, -9.81, 0));
  Collider plate;  // plane y = 0
  s.colliders.push_back(plate);
  s.collider_heat.push_back({0, 400.0, 5e4});
  return s;
}

struct Shape {
  double top = -1e9, bottom = 1e9, width_x = 0, width_z = 0;
};
Shape shape_of(const Phyxels& p) {
  Shape s;
  double x0 = 1e9, x1 = -1e9, z0 = 1e9, z1 = -1e9;
  for (const Vec3& x : p.position) {
    s.top = std::max(s.top, x.y()), s.bottom = std::min(s.bottom, x.y());
    x0 = std::min(x0, x.x()), x1 = std::max(x1, x.x());
    z0 = std::min(z0, x.z()), z1 = std::max(z1, x.z());
  }
  s.width_x = x1 - x0, s.width_z = z1 - z0;
  return s;
}

// Volume from the SPH density relative to the rest density: sum_i v_i rho0_i / rho_i. Each
// phyxel's volume grows as its density falls, and phyxels at a free surface start with their
// own (deficient) rest density, so the estimate is exact at the start.
double sph_volume(const Simulator& sim) {
  std::vector<double> rho;
  FluidForces::compute_density(sim.phyxels(), *sim.sph_neighbors(), rho);
  const auto& rho0 = sim.fluid()->rest_density();
  double v = 0;
  for (std::size_t i = 0; i < rho.size(); ++i) v += sim.phyxels().volume[i] * rho0[i] / rho[i];
  return v;
}

TEST(Melting, BlockOnHotPlateSpreadsIntoPuddle) {
  Simulator sim(block_on_hot_plate());
  ASSERT_NE(sim.fluid(), nullptr);
  const Phyxels& p = sim.phyxels();
  double mass0 = 0;
  for (double m : p.mass) mass0 += m;
  const Shape s0 = shape_of(p);
  const double v0 = sph_volume(sim);
  double lowest = 1e9;
  for (int frame = 1; frame <= 30; ++frame) {
    sim.advance_to(frame * 0.05);
    for (const Vec3& x : p.position) lowest = std::min(lowest, x.y());
  }
  const Shape s1 = shape_of(p);
  double mass1 = 0, melted = 0;
  for (double m : p.mass) mass1 += m;
  for (double phi : p.liquid_fraction) melted += phi;
  melted /= p.size();
  const double v1 = sph_volume(sim);
  RecordProperty("height_ratio", std::to_string((s1.top - s1.bottom) / (s0.top - s0.bottom)));
  RecordProperty("width_ratio", std::to_string(s1.width_x / s0.width_x));
  RecordProperty("volume_ratio", std::to_string(v1 / v0));
  EXPECT_GT(melted, 0.9) << "mean liquid fraction";
  EXPECT_LT(s1.top, s0.top - 0.3 * (s0.top - s0.bottom)) << "lower";
  EXPECT_GT(s1.width_x, 1.3 * s0.width_x) << "wider in x";
  EXPECT_GT(s1.width_z, 1.3 * s0.width_z) << "wider in z";
  EXPECT_NEAR(v1 / v0, 1.0, 0.05) << "volume from SPH density (measured +2.7%)";
  EXPECT_GE(lowest, 0.0) << "a phyxel went below the plate";
  EXPECT_EQ(mass1, mass0);
}

// A fully liquid blob with random velocities, no gravity or colliders: the pressure and
// viscosity pairs cancel, so the total momentum stays put.
TEST(Melting, LiquidForcesConserveMomentum) {
  BodySetup b = test::lattice_box(6, 6, 6, kSpacing, 0.2);
  b.thermal = ThermalParams{1.0, 1000.0, 340.0};
  b.melting = MeltingParams{320.0, 330.0, 0.0, 5.0, 0.0};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (std::size_t i = 0; i < b.rest.size(); ++i) b.velocity.emplace_back(u(rng), u(rng), u(rng));
  Simulator sim(test::single_body(b));
  auto momentum = [&] {
    Vec3 m = Vec3::Zero();
    for (std::size_t i = 0; i < sim.phyxels().size(); ++i)
      m += sim.phyxels().mass[i] * sim.phyxels().velocity[i];
    return m;
  };
  const Vec3 m0 = momentum();
  sim.advance_to(0.2);
  const double scale = 1e-3 * 0.2;  // total mass times the velocity scale
  EXPECT_LT((momentum() - m0).norm(), 1e-12 * scale);
  EXPECT_GT(sim.substeps(), 10u);
}

std::vector<Vec3> melt_with_threads(int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  // Small and short (the machine's other work makes two-thread barriers slow), but with every
  // stage active: the block starts inside the melting range.
  Simulator sim(block_on_hot_plate(5, 4, 325.0));
  sim.advance_to(0.04);
  omp_set_num_threads(before);
  return sim.phyxels().position;
}

TEST(Melting, BitIdenticalForOneAndTwoThreads) {
  const std::vector<Vec3> a = melt_with_threads(1), b = melt_with_threads(2);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a[i][c], b[i][c]) << "phyxel " << i;
}

// Heat is stepped once per many substeps (sim/heat.h, max_interval), against the same run with
// a heat step every substep: the block melting on the plate for 0.6 s, the front part way up.
// The liquid's flow tells the runs' phyxels apart, so the block is compared as a whole (heat
// content, melted share, height); the solid one, the same block that does not melt, phyxel by
// phyxel.
TEST(Melting, HeatLumpedOverSubstepsAgreesWithAStepEverySubstep) {
  for (const bool melts : {true, false}) {
    SimulationSetup lumped = block_on_hot_plate();
    if (!melts) lumped.bodies[0].melting.reset();
    SimulationSetup every = lumped;
    every.lump_heat = false;
    Simulator a(lumped), b(every);
    for (int frame = 1; frame <= 12; ++frame)
      a.advance_to(frame * 0.05), b.advance_to(frame * 0.05);
    const Phyxels &p = a.phyxels(), &q = b.phyxels();
    const double n = static_cast<double>(p.size());
    double t_max = 0, t = 0, t_ref = 0, phi = 0, phi_ref = 0, y = 0, y_ref = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      t_max = std::max(t_max, std::abs(p.temperature[i] - q.temperature[i]));
      t += p.temperature[i] / n, t_ref += q.temperature[i] / n;
      if (melts) phi += p.liquid_fraction[i] / n, phi_ref += q.liquid_fraction[i] / n;
      y += p.position[i].y() / n, y_ref += q.position[i].y() / n;
    }
    SCOPED_TRACE(melts ? "melting" : "solid");
    RecordProperty(melts ? "melting_heat_steps" : "solid_heat_steps",
                   std::to_string(a.heat()->steps()) + " of " + std::to_string(b.heat()->steps()));
    // Measured: melting 286 of 1820 steps, mean T +0.26 K, mean phi 0.657 / 0.655, mean height
    // +0.13 mm; solid 37 of 564, mean T +0.10 K, largest difference 1.18 K (of 85 K).
    EXPECT_LT(5 * a.heat()->steps(), b.heat()->steps()) << "lumped heat steps";
    EXPECT_NEAR(t, t_ref, 0.5) << "mean temperature (K)";
    EXPECT_NEAR(y, y_ref, 0.05 * kSpacing) << "mean height (m)";
    if (melts) {
      EXPECT_GT(phi_ref, 0.2) << "the reference has melted in part";
      EXPECT_LT(phi_ref, 0.9) << "the reference has melted in part";
      EXPECT_NEAR(phi, phi_ref, 0.01) << "mean liquid fraction";
    } else {
      EXPECT_LT(t_max, 2.0) << "largest temperature difference (K)";
    }
  }
}

// A liquid block (345 K, above the melting range) spreads on a plate held at 345 K for 0.3 s;
// then the plate is turned cold (250 K) and the puddle freezes. Melting bodies are rebased while
// their liquid flows, so the frozen puddle stays a puddle: its height stays within 1.2x of the
// melted height (without the rebases it sprang back up to 1.1-2.1x the block's height, 6-11x
// the puddle's; before melting was made reversible, the liquid never froze at all).
TEST(Melting, PuddleThatCoolsStaysAPuddle) {
  BodySetup b = test::lattice_box(6, 4, 6, kSpacing, 0.1);
  for (Vec3& x : b.rest) x.y() += 0.5 * kSpacing;
  b.material.young = 2e4;
  b.material.damping = 0.0;
  b.thermal = ThermalParams{300.0, 1000.0, 345.0};
  b.melting = MeltingParams{320.0, 330.0, 0.0, 1.0, 0.0};
  SimulationSetup s = test::single_body(b, Vec3(0, -9.81, 0));
  s.colliders.push_back(Collider{});  // plane y = 0
  s.collider_heat.push_back({0, 345.0, 1e5});
  Simulator sim(s);
  const Phyxels& p = sim.phyxels();
  const Shape s0 = shape_of(p);
  const double h0 = s0.top - s0.bottom;
  sim.advance_to(0.3);
  const Shape melted = shape_of(p);
  const double hm = melted.top - melted.bottom;
  double liquid = 0;
  for (double phi : p.liquid_fraction) liquid += phi / p.size();
  EXPECT_GT(liquid, 0.99);
  EXPECT_LT(hm, 0.5 * h0) << "it spread";
  sim.mutable_heat()->set_collider_temperature(0, 250.0);
  double highest = hm, lowest = 1e9;
  for (int k = 1; k <= 6; ++k) {
    sim.advance_to(0.3 + 0.05 * k);
    const Shape sk = shape_of(p);
    highest = std::max(highest, sk.top - sk.bottom);
    lowest = std::min(lowest, sk.bottom);
  }
  double frozen = 0;
  for (double phi : p.liquid_fraction) frozen = std::max(frozen, phi);
  EXPECT_EQ(frozen, 0.0) << "every phyxel solid again";
  EXPECT_LT(highest, 1.2 * hm) << "melted height " << hm << ", block " << h0;
  EXPECT_GT(shape_of(p).width_x, 1.5 * s0.width_x);
  EXPECT_GE(lowest, 0.0);
  EXPECT_GT(sim.reference_update()->rebases(), 0u);
}

// Plastic limits follow the melting state: yield falls linearly to 0 across the melting range.
TEST(Melting, YieldFollowsTheLiquidFraction) {
  BodySetup b = test::lattice_box(4, 4, 4, kSpacing, 0.1);
  b.material.plasticity = {0.02, 30.0, 0.3, 0.0};
  b.thermal = ThermalParams{1e-3, 1000.0, 325.0};  // halfway through [320, 330]
  b.melting = MeltingParams{320.0, 330.0, 0.0, 1.0, 0.0};
  Simulator sim(test::single_body(b));
  sim.step(sim.time_step());
  ASSERT_NE(sim.plasticity(), nullptr);
  for (std::size_t i = 0; i < sim.phyxels().size(); ++i) {
    const double phi = sim.phyxels().liquid_fraction[i];
    ASSERT_NEAR(phi, 0.5, 1e-3);
    EXPECT_DOUBLE_EQ(sim.plasticity()->limits().yield[i], (1 - phi) * 0.02);
  }
}

}  // namespace
}  // namespace pba
