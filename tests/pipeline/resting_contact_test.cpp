// A body placed on the ground as a job writes it: `position` = half its height above the plane,
// so its lowest phyxels sit half a spacing (less the sampler's jitter) above the ground, inside
// their contact radius (0.4 r_bar, about 0.7 of the spacing). Projecting them out at the first
// substep compressed the bottom layer by a third of a spacing at once: an undamped 8 cm box of
// the default material went from 0.2 J to 25 J within the first frame and was stopped as
// unstable, and a melting wax box at damping 0.001 s was stopped at frame 1. The simulator now
// takes each phyxel's starting clearance as its radius (Simulator::set_contact_radii), so the
// body rests where it was placed.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

namespace pba {
namespace {

std::string resting_box(double spacing, const std::string& rotation = "[0.0, 0.0, 0.0]") {
  return "[[object]]\nshape = \"box\"\nsize = [0.08, 0.08, 0.08]\nposition = [0.0, 0.04, 0.0]\n"
         "rotation = " +
         rotation + "\nphyxel_spacing = " + std::to_string(spacing) +
         "\n[object.material]\ndamping = 0.0\n"
         "[[collider]]\ntype = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\n";
}

Vec3 centre(const Phyxels& p) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : p.position) c += x;
  return c / static_cast<double>(p.size());
}

// Undamped, so the energy has nowhere to go: it stays what it was, and the box stays put.
void expect_rests(const std::string& job) {
  Simulator sim(build_scene(parse_job(job, "resting.toml"), false).sim);
  const double e0 = sim.energy().total();
  const Vec3 c0 = centre(sim.phyxels());
  for (int frame = 1; frame <= 6; ++frame) {
    sim.advance_to(frame / 30.0);
    const double e = sim.energy().total();
    ASSERT_NEAR(e, e0, 0.01 * e0) << "frame " << frame;
    EXPECT_LT((centre(sim.phyxels()) - c0).norm(), 1e-3) << "frame " << frame;
  }
}

TEST(RestingContact, AnUndampedBoxPlacedOnTheGroundRestsThere) {
  expect_rests(resting_box(0.02));
}

TEST(RestingContact, AtAFinerSpacingToo) {
  expect_rests(resting_box(0.01));
}

TEST(RestingContact, AnUndampedBoxTurnedAboutTheVerticalRestsThere) {
  expect_rests(resting_box(0.02, "[0.0, 30.0, 0.0]"));
}

// A body started well inside the ground is still pushed out: the clearance is taken as the
// radius only down to half of it.
TEST(RestingContact, ABodyStartedDeepInTheGroundIsPushedOut) {
  std::string job = resting_box(0.02);
  job.replace(job.find("position = [0.0, 0.04, 0.0]"), 27, "position = [0.0, 0.03, 0.0]");
  Simulator sim(build_scene(parse_job(job, "deep.toml"), false).sim);
  sim.advance_to(0.01);
  double lowest = INFINITY;
  for (const Vec3& x : sim.phyxels().position) lowest = std::min(lowest, x.y());
  EXPECT_GT(lowest, 0.005);
}

}  // namespace
}  // namespace pba
