// The frame-level watchdog (sim/watchdog.h): a real explosion stops naming frame, time, phyxel
// and quantity; the energy it knows about (liquid pressure) is counted, not taken for one.
#include "sim/watchdog.h"

#include <gtest/gtest.h>

#include <string>

#include "test_bodies.h"
#include "util/error.h"

namespace pba {
namespace {

// An undamped box stepped at three times its stable step blows up within a few frames.
TEST(Watchdog, ExplosionStopsNamingFrameTimePhyxelAndEnergy) {
  BodySetup b = test::lattice_box(4, 4, 4, 0.02, 0.2);
  for (const Vec3& x : b.rest) b.velocity.emplace_back(0.1 * x.y(), 0, 0);
  SimulationSetup s = test::single_body(b);
  s.cfl = 3.0;
  Simulator sim(s);
  Watchdog watchdog(sim);
  std::string message;
  try {
    for (int frame = 1; frame <= 200; ++frame) {
      sim.advance_to(frame * 0.002);
      watchdog.check(sim, frame, sim.deformation_gradients());
    }
  } catch (const SimulationError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "the explosion was not stopped";
  for (const char* part :
       {"at frame ", "(t = ", "total energy grew", "fastest phyxel ", "of object 'box'", " m/s"})
    EXPECT_NE(message.find(part), std::string::npos) << part << " missing in: " << message;
}

// A squeezed liquid stores pressure energy: released, it turns into motion, which the watchdog
// must count as the energy it was (EnergyReport::pressure), not as energy from nowhere.
TEST(Watchdog, CompressedLiquidHasPressureEnergyThatIsReleasedAsMotion) {
  BodySetup b = test::lattice_box(5, 5, 5, 0.02, 0.0);
  b.material.young = 2e5;
  b.thermal = ThermalParams{1.0, 2500.0, 400.0};  // far above melting: liquid from the start
  b.melting = MeltingParams{318.0, 328.0, 0.0, 0.0, 0.0};
  SimulationSetup s = test::single_body(b);
  Simulator sim(s);
  sim.advance_to(1e-4);  // densities of the rest state (liquid fraction set by the heat stage)
  EXPECT_NEAR(sim.energy().pressure, 0.0, 1e-12);
  Phyxels& p = sim.mutable_phyxels();
  const Vec3 c(0.05, 0.05, 0.05);
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = c + 0.9 * (p.position[i] - c);
  sim.step(1e-7);  // densities of the squeezed state
  const double pressure = sim.energy().pressure;
  EXPECT_GT(pressure, 0.0);
  const EnergyReport start = sim.energy();
  sim.advance_to(sim.time() + 0.01);
  const EnergyReport end = sim.energy();
  EXPECT_GT(end.kinetic, 0.1 * pressure);                   // the pressure pushed the liquid apart
  EXPECT_LT(end.total(), start.total() + 0.25 * pressure);  // without gaining energy
}

}  // namespace
}  // namespace pba
