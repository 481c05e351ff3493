// `[[object.pin]] mirror` (docs/job-format.md): the pinned phyxels of the box become clamp ghosts
// (sim/clamp_mirror.h) whose images through the named face are interpolated exactly for affine
// fields (the job lattice is symmetric about the face, so most images are phyxels); and the
// scene runs.
#include <gtest/gtest.h>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"

namespace pba {
namespace {

// A beam from x = -0.025 to 0.425 (spacing 0.0125: two layers behind the wall face x = 0).
const char* kJob = R"(
[[object]]
shape = "box"
size = [0.45, 0.05, 0.05]
position = [0.2, 0.5, 0.0]
phyxel_spacing = 0.0125
[[object.pin]]
min = [-0.1, 0.4, -0.1]
max = [0.0, 0.6, 0.1]
mirror = "+x"
)";

TEST(ClampGhostJob, PinnedPhyxelsMirrorTheBodyThroughTheFace) {
  const Scene scene = build_scene(parse_job(kJob, "job.toml"));
  const BodySetup& b = scene.sim.bodies.at(0);
  std::size_t pinned = 0;
  for (std::uint8_t p : b.pinned) pinned += p;
  ASSERT_GT(pinned, 0u);
  const ClampGhosts& c = b.ghosts;
  EXPECT_EQ(c.ghost.size(), pinned);  // every pinned phyxel lies behind the face
  for (std::size_t k = 0; k < c.ghost.size(); ++k) {
    const Vec3 g = b.rest[c.ghost[k]];
    const Vec3 image(-g.x(), g.y(), g.z());
    double sum = 0;
    Vec3 centre = Vec3::Zero();
    for (std::uint32_t e = c.offset[k]; e < c.offset[k + 1]; ++e) {
      EXPECT_FALSE(b.pinned[c.source[e]]);
      sum += c.weight[e];
      centre += c.weight[e] * b.rest[c.source[e]];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);  // exact for constant and linear fields
    EXPECT_NEAR((centre - image).norm(), 0.0, 1e-12);
  }
  Simulator sim(scene.sim);
  for (int k = 0; k < 200; ++k) sim.step(sim.time_step());  // under gravity: it sags
  double sag = 0;
  for (std::size_t i = 0; i < sim.phyxels().size(); ++i)
    sag = std::max(sag, sim.phyxels().rest[i].y() - sim.phyxels().position[i].y());
  EXPECT_GT(sag, 0.0);
}

}  // namespace
}  // namespace pba
