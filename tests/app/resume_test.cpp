// --resume (pipeline/checkpoint.h): a simulation killed with SIGKILL at random moments (several
// seeds) and resumed until it finishes leaves a cache byte-identical to an uninterrupted run's;
// a render stopped by SIGINT checkpoints the frame under way and, resumed, writes the same video
// and PNG frames; a checkpoint of another job is refused with exit 2.
#include <gtest/gtest.h>

#include <csignal>
#include <random>
#include <thread>

#include "../pipeline/e2e_util.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::TempDir;
namespace fs = std::filesystem;

// Two bodies (contact) falling onto a plane, plastic (reference updates): small and quick, with
// enough frames for kills to land between checkpoints.
const char* kTinyJob = R"(
[simulation]
duration = 2.0
[[object]]
shape = "sphere"
size = [0.08]
position = [0.0, 0.2, 0.0]
phyxel_spacing = 0.03
surfel_spacing = 0.03
[object.material]
young = 1.0e4
[object.material.plasticity]
yield = 0.002
creep = 50.0
max = 0.3
flow = 0.02
[[object]]
shape = "box"
size = [0.1, 0.1, 0.1]
position = [0.02, 0.45, 0.0]
phyxel_spacing = 0.04
surfel_spacing = 0.04
[object.material]
young = 1.0e4
[[collider]]
type = "plane"
[camera]
position = [0.0, 0.3, 0.8]
target = [0.0, 0.1, 0.0]
[render]
width = 64
height = 48
fps = 20
)";

using e2e::expect_same_files;

std::vector<std::string> args(std::vector<std::string> base, bool resume) {
  if (resume) base.push_back("--resume");
  return base;
}

TEST(Resume, SimulationKilledAtRandomMomentsResumesToTheSameCache) {
  TempDir tmp;
  const std::string job = tmp.file("tiny.toml");
  e2e::write_text(job, kTinyJob);
  const fs::path ref = tmp.path() / "ref";
  const e2e::ProcessResult r0 = e2e::run_pba(
      {"simulate", job, "--cache", ref.string(), "--quiet", "--threads", "1"}, tmp.path());
  ASSERT_EQ(r0.exit_code, 0) << describe(r0);
  ASSERT_FALSE(fs::exists(ref / "checkpoint.pbak")) << "a finished run removes its checkpoint";
  int resumed_from_checkpoint = 0;
  for (const unsigned seed : {1u, 2u, 3u, 4u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> moment(0.0, r0.seconds);
    const fs::path dir = tmp.path() / ("run" + std::to_string(seed));
    const std::vector<std::string> base = {
        "simulate", job, "--cache", dir.string(), "--threads", "1", "--checkpoint-every", "3"};
    int kills = 0;
    for (int attempt = 0; attempt < 20; ++attempt) {
      e2e::Child child(args(base, attempt > 0), tmp.path());
      const double at = kills < 3 ? moment(rng) : 1e9;  // three kills, then to the end
      while (child.running() && child.elapsed() < at)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (child.running()) child.signal(SIGKILL);
      const e2e::ProcessResult r = child.wait(300);
      if (r.killed) {
        ++kills;
        continue;
      }
      // Finished (perhaps just before the kill); without three kills yet, run it again.
      ASSERT_EQ(r.exit_code, 0) << "seed " << seed << " attempt " << attempt << "\n" << describe(r);
      resumed_from_checkpoint += r.err.find("resuming after frame") != std::string::npos;
      if (kills >= 3) break;
    }
    expect_same_files(ref, dir);
  }
  EXPECT_GT(resumed_from_checkpoint, 0)
      << "no run resumed from a checkpoint: the test proves little";
}

TEST(Resume, InterruptedRenderResumesToTheSameVideoAndFrames) {
  TempDir tmp;
  const std::string job = tmp.file("tiny.toml");
  e2e::write_text(job, kTinyJob);
  const auto render = [&](const std::string& name, bool resume) {
    const fs::path d = tmp.path() / name;
    return args({"render", job, "-o", (d / "v.mp4").string(), "--png-dir", (d / "png").string(),
                 "--cache", (d / "cache").string(), "--threads", "1", "--checkpoint-every", "0"},
                resume);
  };
  const e2e::ProcessResult r0 = e2e::run_pba(render("ref", false), tmp.path());
  ASSERT_EQ(r0.exit_code, 0) << describe(r0);

  e2e::Child child(render("run", false), tmp.path());
  const fs::path cache = tmp.path() / "run" / "cache";
  ASSERT_TRUE(child.wait_until([&] { return e2e::list_dir(cache).size() >= 8; }, 300, 0.005))
      << describe(child.wait());
  child.signal(SIGINT);
  const e2e::ProcessResult r1 = child.wait(child.elapsed() + 120);
  EXPECT_EQ(r1.exit_code, 128 + SIGINT) << describe(r1);
  EXPECT_NE(r1.err.find("with --resume (and the same --cache) to continue"), std::string::npos)
      << describe(r1);
  ASSERT_TRUE(fs::exists(cache / "checkpoint.pbak")) << "the interrupt must leave a checkpoint";
  EXPECT_FALSE(fs::exists(tmp.path() / "run" / "v.mp4"));

  const e2e::ProcessResult r2 = e2e::run_pba(render("run", true), tmp.path());
  ASSERT_EQ(r2.exit_code, 0) << describe(r2);
  EXPECT_NE(r2.err.find("resuming after frame"), std::string::npos) << describe(r2);
  EXPECT_TRUE(e2e::read_text((tmp.path() / "ref" / "v.mp4").string()) ==
              e2e::read_text((tmp.path() / "run" / "v.mp4").string()))
      << "the resumed video differs";
  expect_same_files(tmp.path() / "ref" / "png", tmp.path() / "run" / "png");
  expect_same_files(tmp.path() / "ref" / "cache", cache);
}

TEST(Resume, CheckpointOfAnotherJobIsRefused) {
  TempDir tmp;
  const std::string job = tmp.file("tiny.toml");
  e2e::write_text(job, kTinyJob);
  const fs::path dir = tmp.path() / "cache";
  e2e::Child child({"simulate", job, "--cache", dir.string(), "--threads", "1"}, tmp.path());
  ASSERT_TRUE(child.wait_until([&] { return e2e::list_dir(dir).size() >= 4; }, 300, 0.005))
      << describe(child.wait());
  child.signal(SIGTERM);
  ASSERT_EQ(child.wait(child.elapsed() + 120).exit_code, 128 + SIGTERM);
  ASSERT_TRUE(fs::exists(dir / "checkpoint.pbak"));
  const e2e::ProcessResult r = e2e::run_pba({"simulate", job, "--cache", dir.string(), "--resume",
                                             "--set", "object[0].material.young=2e5"},
                                            tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("checkpoint of another job"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("young"), std::string::npos) << "the message names the key\n" << describe(r);
  const e2e::ProcessResult no_cache = e2e::run_pba({"simulate", job, "--resume"}, tmp.path());
  EXPECT_EQ(no_cache.exit_code, 2) << describe(no_cache);
  EXPECT_NE(no_cache.err.find("--resume: needs --cache"), std::string::npos) << describe(no_cache);
}

}  // namespace
}  // namespace pba
