// A wax box melting on a hot plate, written as a job (issue 18): the watchdog used to stop it at
// the first frames ("total energy grew ... with no source") because it did not count the
// liquid's pressure energy and charged the rebases by the unscaled elastic energy. Now it runs
// to the end, and the melt is real (the bottom is liquid, the box has slumped).
#include <gtest/gtest.h>

#include <algorithm>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"
#include "sim/watchdog.h"
#include "test_jobs.h"

namespace pba {
namespace {

const std::string kWaxBox = test::wax_box_on_a_hot_plate("name = \"wax\"\n");

TEST(MeltingJob, WaxBoxOnAHotPlateMeltsToTheEndWithoutAWatchdogStop) {
  Simulator sim(build_scene(parse_job(kWaxBox, "wax.toml"), false).sim);
  Watchdog watchdog(sim);
  double top0 = -INFINITY;
  for (const Vec3& x : sim.phyxels().position) top0 = std::max(top0, x.y());
  for (int frame = 1; frame <= 12; ++frame) {
    sim.advance_to(0.1 * frame);
    ASSERT_NO_THROW(watchdog.check(sim, frame, sim.deformation_gradients())) << "frame " << frame;
  }
  const Phyxels& p = sim.phyxels();
  double top = -INFINITY, liquid = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    top = std::max(top, p.position[i].y()), liquid = std::max(liquid, p.liquid_fraction[i]);
  EXPECT_GT(liquid, 0.99);       // the bottom has melted
  EXPECT_LT(top, top0 - 0.005);  // and the box has slumped
}

}  // namespace
}  // namespace pba
