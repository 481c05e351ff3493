// Checkpoint state (sim/state_archive.h): a simulator, watchdog and frame builder written at a
// frame and read into new ones built from the same job continue exactly like the originals, for
// jobs that use every stage with state: plastic flow with reference updates, contact between
// bodies, colliders and damping; heat, melting, the liquid and the multi surface. The whole state
// and every later splat frame must be byte-identical.
#include <gtest/gtest.h>

#include <cstring>

#include "job/job_parser.h"
#include "pipeline/frame_builder.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"
#include "sim/state_archive.h"
#include "sim/watchdog.h"
#include "test_jobs.h"

namespace pba {
namespace {

const char* kPlasticBar = R"(
[simulation]
cfl = 0.6
contact_friction = 0.5
[[object]]
name = "bar"
shape = "box"
size = [0.64, 0.06, 0.09]
position = [0.0, 0.138, 0.0]
phyxel_spacing = 0.03
surfel_spacing = 0.02
[object.material]
young = 2.0e5
volume_stiffness = 2.0e4
damping = 0.0005
hourglass = 0.1
[object.material.plasticity]
yield = 0.004
creep = 60.0
max = 0.3
flow = 0.02
[[object]]
name = "weight"
shape = "box"
size = [0.1, 0.1, 0.1]
position = [0.0, 0.3, 0.0]
velocity = [0.0, -2.0, 0.0]
phyxel_spacing = 0.04
surfel_spacing = 0.03
[object.material]
density = 5000.0
young = 6.0e5
damping = 0.0005
[[collider]]
type = "plane"
[[collider]]
type = "box"
min = [-0.32, 0.0, -0.08]
max = [-0.22, 0.1, 0.08]
[[collider]]
type = "box"
min = [0.22, 0.0, -0.08]
max = [0.32, 0.1, 0.08]
[render]
fps = 20
)";

// The multi surface on the melting wax (its splats are part of the state).
const std::string kWaxOnAHotPlate = test::wax_box_on_a_hot_plate(
    "surfel_spacing = 0.012\nsurface = \"multi\"\n", "[render]\nfps = 10\n");

// What a run carries: the simulator, its watchdog and the frame builder, built as run_job does.
struct Runner {
  Scene scene;
  Simulator sim;
  Watchdog watchdog;
  FrameBuilder builder;
  int fps;
  explicit Runner(const JobSpec& job)
      : scene(build_scene(job)),
        sim(scene.sim),
        watchdog(sim),
        builder(sim, scene.surfels, scene.static_surfels, job.render, object_colors(job),
                scene.multi_surface),
        fps(job.render.fps) {}
  SplatFrame frame(int k) {
    sim.advance_to(static_cast<double>(k) / fps);
    const std::vector<Mat3> f = sim.deformation_gradients();
    watchdog.check(sim, k, f);
    return builder.build(sim, f);
  }
  std::string state() {
    StateWriter w;
    w(sim, watchdog, builder);
    return w.bytes();
  }
};

bool same_bytes(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0;
}

void expect_resumes_exactly(std::string_view toml, int checkpoint_frame, int frames) {
  const JobSpec job = parse_job(toml, "job.toml");
  Runner original(job);
  for (int k = 0; k <= checkpoint_frame; ++k) original.frame(k);
  const std::string checkpoint = original.state();

  Runner resumed(job);
  StateReader reader(checkpoint, "checkpoint");
  reader(resumed.sim, resumed.watchdog, resumed.builder);
  ASSERT_TRUE(reader.done());
  ASSERT_TRUE(resumed.state() == checkpoint) << "read back, the state must be the same bytes";
  for (int k = checkpoint_frame + 1; k < frames; ++k) {
    const SplatFrame a = original.frame(k), b = resumed.frame(k);
    ASSERT_TRUE(same_bytes(a.centers, b.centers) && same_bytes(a.axis_u, b.axis_u) &&
                same_bytes(a.colors, b.colors))
        << "splat frame " << k << " differs after resuming at frame " << checkpoint_frame;
  }
  EXPECT_TRUE(original.state() == resumed.state()) << "the state differs at the end";
  EXPECT_EQ(original.sim.substeps(), resumed.sim.substeps());
}

TEST(CheckpointState, PlasticFlowWithContactResumesBitIdentically) {
  expect_resumes_exactly(kPlasticBar, 5, 12);
  // The run must reach the stages it claims to test: contact and reference updates.
  Runner run(parse_job(kPlasticBar, "job.toml"));
  for (int k = 0; k < 12; ++k) run.frame(k);
  ASSERT_NE(run.sim.reference_update(), nullptr);
  EXPECT_GT(run.sim.reference_update()->rebases(), 1u);
  EXPECT_NE(run.sim.contact(), nullptr);
}

TEST(CheckpointState, MeltingWaxWithTheMultiSurfaceResumesBitIdentically) {
  expect_resumes_exactly(kWaxOnAHotPlate, 4, 9);
  Runner run(parse_job(kWaxOnAHotPlate, "job.toml"));
  for (int k = 0; k < 9; ++k) run.frame(k);
  double liquid = 0;
  for (double l : run.sim.phyxels().liquid_fraction) liquid = std::max(liquid, l);
  EXPECT_GT(liquid, 0.5) << "the wax must melt within the test";
}

TEST(CheckpointState, ATruncatedStateIsAnInputError) {
  Runner run(parse_job(kWaxOnAHotPlate, "job.toml"));
  const std::string state = run.state();
  const std::string cut = state.substr(0, state.size() / 2);
  StateReader reader(cut, "cut.pbak");
  EXPECT_THROW(reader(run.sim, run.watchdog, run.builder), InputError);
}

}  // namespace
}  // namespace pba
