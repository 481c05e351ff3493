// Impacts written as a newcomer writes them (issue 18): default material (E = 1e7, damping
// 0.02 s), default cfl, dropped onto the ground. The implicit damping solve used to spread the
// contact layer's push into the ground through the body before the collider cancelled it, so
// total energy grew 3-4x at impact and the watchdog stopped the run (sim/colliders.h). Each
// case starts just above the ground with the speed of its drop, to skip the free fall.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

namespace pba {
namespace {

std::string drop_job(const std::string& object, double height, double bottom, double drop,
                     const std::string& material = "") {
  const double v = std::sqrt(2 * 9.81 * drop);
  return "[[object]]\n" + object + "\nposition = [0.0, " + std::to_string(bottom + height / 2) +
         ", 0.0]\nvelocity = [0.0, " + std::to_string(-v) + ", 0.0]\n" + material +
         "\n[[collider]]\ntype = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\n";
}

struct Extent {
  double low = INFINITY, high = -INFINITY;
  double height() const { return high - low; }
};
Extent vertical_extent(const Phyxels& p) {
  Extent e;
  for (const Vec3& x : p.position) e.low = std::min(e.low, x.y()), e.high = std::max(e.high, x.y());
  return e;
}

// Total energy (kinetic + gravity + elastic) never rises above its value before the impact by
// more than a tenth of the kinetic energy at impact: contact and damping only take energy out.
void expect_no_energy_gain(const std::string& job, double seconds) {
  Simulator sim(build_scene(parse_job(job, "drop.toml"), false).sim);
  const EnergyReport start = sim.energy();
  double worst = -INFINITY;
  for (int k = 1; k <= 40; ++k) {
    sim.advance_to(seconds * k / 40);
    worst = std::max(worst, sim.energy().total() - start.total());
  }
  EXPECT_LT(worst, 0.1 * start.kinetic) << "energy at impact " << start.total() << " J";
  EXPECT_LT(sim.energy().total(), start.total());  // the impact dissipated energy
}

TEST(ImpactJob, DefaultMaterialBoxDroppedThirtyCentimetresGainsNoEnergy) {
  expect_no_energy_gain(
      drop_job("shape = \"box\"\nsize = [0.1, 0.1, 0.1]\nphyxel_spacing = 0.0125", 0.1, 0.012, 0.3),
      0.03);
}

TEST(ImpactJob, DefaultMaterialRotatedCylinderGainsNoEnergy) {
  expect_no_energy_gain(drop_job("shape = \"cylinder\"\nsize = [0.05, 0.1]\nrotation = [30.0, "
                                 "0.0, 20.0]\nphyxel_spacing = 0.02",
                                 0.2, 0.0, 0.3),  // centre 10 cm up: clear of the ground
                        0.06);
}

// A soft elastic ball keeps its shape: after the impact it rests at >= 97 % of its height (the
// contact layer used to stay crushed at det F = 0.11, the ball 11 % lower).
TEST(ImpactJob, SoftBallRecoversItsHeightAfterImpact) {
  const std::string job =
      drop_job("shape = \"sphere\"\nsize = [0.05]\nphyxel_spacing = 0.0125", 0.1, 0.01, 0.4,
               "[object.material]\nyoung = 1.0e5\nvolume_stiffness = 1.0e4\n"
               "damping = 0.02\n");  // at rest by 0.6 s: what the test measures is the height
  Simulator sim(build_scene(parse_job(job, "drop.toml"), false).sim);
  const double free_height = vertical_extent(sim.phyxels()).height();
  sim.advance_to(0.6);
  const Extent rest = vertical_extent(sim.phyxels());
  EXPECT_GT(rest.height(), 0.97 * free_height);
  double det_min = INFINITY;
  for (const Mat3& f : sim.deformation_gradients()) det_min = std::min(det_min, f.determinant());
  EXPECT_GT(det_min, 0.8);
  double speed = 0;
  for (const Vec3& v : sim.phyxels().velocity) speed = std::max(speed, v.norm());
  EXPECT_LT(speed, 0.05);  // at rest
}

}  // namespace
}  // namespace pba
