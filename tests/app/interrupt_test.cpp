// Interrupted runs: SIGINT or SIGTERM during `pba render` stops it between substeps with exit
// code 128 + signal, says where the simulation stopped, and leaves neither the requested video
// nor any temporary (.partial) file. Promptness is judged by the simulated time reached, not by
// a clock: a run that only stopped at the end of a frame would have reached the frame's time.
#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <thread>

#include "../pipeline/e2e_util.h"
#include "../pipeline/test_jobs.h"

namespace pba {
namespace {

using e2e::TempDir;
namespace fs = std::filesystem;

// A job that takes far longer than the test waits (601 frames), so the signal always lands
// in the middle of the run.
const std::string kLongJob = test::falling_sphere_job(
    "20.0", "0.025", test::kSoftUndamped, "restitution = 0.5\n",
    test::sphere_view("160", "120", "30") + "[output]\npreset = \"ultrafast\"\n");

// The simulated time in "pba: interrupted at t = 0.431 s of the simulation; ...", or -1.
double stopped_at(const std::string& err) {
  const std::string key = "pba: interrupted at t = ";
  const std::size_t at = err.find(key);
  return at == std::string::npos ? -1.0 : std::stod(err.substr(at + key.size()));
}

void interrupt_render(int sig, bool with_pngs) {
  TempDir tmp;
  const std::string job = tmp.file("long.toml");
  e2e::write_text(job, kLongJob);
  const fs::path out = tmp.path() / "out", png = tmp.path() / "png";
  fs::create_directories(out);
  std::vector<std::string> args = {"render", job, "-o", (out / "long.mp4").string(), "--quiet"};
  if (with_pngs) args.insert(args.end(), {"--png-dir", png.string()});
  e2e::Child child(args, tmp.path());

  // Wait until the encoder has its temporary file open and the first PNG is written (so there
  // is something to clean up), and at least 1 s has passed.
  bool started = false;
  child.wait_until(
      [&] {
        started = !e2e::partial_files(out).empty() && (!with_pngs || !e2e::list_dir(png).empty());
        return started && child.elapsed() >= 1.0;
      },
      30);
  ASSERT_TRUE(child.running()) << "pba ended before it was interrupted\n"
                               << e2e::describe(child.wait());
  ASSERT_TRUE(started) << "no temporary video file (or PNG frame) appeared: " << out << ": "
                       << e2e::join(e2e::list_dir(out));

  child.signal(sig);
  const e2e::ProcessResult r = child.wait(child.elapsed() + 60);
  EXPECT_EQ(r.exit_code, 128 + sig) << e2e::describe(r);
  const double t = stopped_at(r.err);
  EXPECT_GT(t, 0.0) << e2e::describe(r);
  EXPECT_LT(t, 20.0) << "the whole clip was simulated\n" << e2e::describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(out)), "") << "files left in the output directory";
  if (with_pngs) {
    EXPECT_EQ(e2e::join(e2e::partial_files(png)), "") << "temporary PNG files left";
  }
}

TEST(Interrupt, SigintStopsRenderAndLeavesNoVideo) {
  interrupt_render(SIGINT, false);
}

TEST(Interrupt, SigtermStopsRenderAndLeavesNoVideoOrPartialPng) {
  interrupt_render(SIGTERM, true);
}

// One output frame per simulated second: each frame is thousands of substeps over 12k phyxels
// (about 6 s of work on one core), so the signal lands inside advance_to and must stop it between
// substeps, not at the next frame. PNG output only: the finished frame 0 stays, nothing partial
// does.
const std::string kLongFrameJob = test::falling_sphere_job("20.0", "0.007", test::kSoftUndamped, "",
                                                           test::sphere_view("64", "48", "1"));

TEST(Interrupt, SigintInsideALongFrameStopsPngRenderBetweenSubsteps) {
  TempDir tmp;
  const std::string job = tmp.file("long_frame.toml");
  e2e::write_text(job, kLongFrameJob);
  const fs::path png = tmp.path() / "png";
  e2e::Child child({"render", job, "--png-dir", png.string(), "--quiet", "--threads", "1"},
                   tmp.path());
  // Frame 0 (the rest state) is written at once; then frame 1 takes seconds.
  // (Generous: sampling and GL start-up are slow under ThreadSanitizer on a loaded machine.)
  child.wait_until([&] { return !e2e::list_dir(png).empty(); }, 300);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(child.running()) << e2e::describe(child.wait());
  ASSERT_EQ(e2e::join(e2e::list_dir(png)), "frame_00000.png")
      << "expected exactly frame 0 after " << child.elapsed() << " s";

  child.signal(SIGINT);
  const e2e::ProcessResult r = child.wait(child.elapsed() + 120);
  EXPECT_EQ(r.exit_code, 128 + SIGINT) << e2e::describe(r);
  // Frame 1 ends at t = 1 s: stopping at the frame's end would say 1.
  const double t = stopped_at(r.err);
  EXPECT_GT(t, 0.0) << e2e::describe(r);
  EXPECT_LT(t, 1.0) << "pba did not stop inside the frame\n" << e2e::describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(png)), "frame_00000.png")
      << "only the completed frame may stay, no partial file";
  // The message says what stayed and where.
  EXPECT_NE(r.err.find(png.string() + ": 1 file, frame_00000.png"), std::string::npos)
      << e2e::describe(r);
}

}  // namespace
}  // namespace pba
