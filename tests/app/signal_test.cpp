// Signals outside the render loop (tests/app/interrupt_test.cpp has the render loop): SIGTERM
// while the scene is being built (validate, render) ends pba at once with 128 + signal and the
// "interrupted" message, a second signal ends it at once even while a stage would finish its
// step first, and an interrupted export says what stays and leaves no manifest.
#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <thread>

#include "../pipeline/e2e_util.h"
#include "../pipeline/test_jobs.h"
#include "sanitizer_build.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::TempDir;
using test::kSlowSceneJob;
namespace fs = std::filesystem;

void wait_seconds(double s) {
  std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

// Until pba runs its main (handlers installed), then a little longer: inside the slow set-up.
void wait_until_running_main(e2e::Child& child) {
  child.wait_until([&] { return child.catches(SIGTERM); }, 120, 0.01);
  wait_seconds(0.3);
}

// A signal before pba-core's main has its handlers (while ~150 libraries load) used to kill pba
// with the default action. The launcher blocks SIGINT / SIGTERM first: sent as soon as it has,
// and a little later (inside the loading), the signal must still end pba through its handler,
// in pba-sim (validate) and pba-core (render) alike.
TEST(Signal, SignalWhileTheLibrariesLoadEndsThroughTheHandler) {
  TempDir tmp;
  const std::string job = tmp.file("slow.toml");
  e2e::write_text(job, kSlowSceneJob);
  int early = 0;  // signals sent before the handler was installed
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"validate", job},
        std::vector<std::string>{"render", job, "-o", tmp.file("out.mp4")}}) {
    for (const double delay : {0.0, 0.0, 0.01, 0.03}) {
      for (const int sig : {SIGTERM, SIGINT}) {
        e2e::Child child(args, tmp.path());
        child.wait_until([&] { return child.blocks(sig) || child.catches(sig); }, 60, 0.0002);
        wait_seconds(delay);
        early += !child.catches(sig);
        child.signal(sig);
        const e2e::ProcessResult r = child.wait(300);
        EXPECT_EQ(r.exit_code, 128 + sig) << args[0] << ", delay " << delay << " s\n"
                                          << describe(r);
        EXPECT_FALSE(r.killed) << "the handler must end pba, not the default action\n"
                               << describe(r);
        EXPECT_NE(r.err.find("interrupted"), std::string::npos) << describe(r);
        EXPECT_EQ(r.out, "") << args[0] << " must not have finished";
      }
    }
  }
  EXPECT_GT(early, 0) << "no signal arrived before main: the test proves nothing";
}

TEST(Signal, SigtermDuringValidateEndsItAtOnce) {
  TempDir tmp;
  const std::string job = tmp.file("slow.toml");
  e2e::write_text(job, kSlowSceneJob);
  e2e::Child child({"validate", job}, tmp.path());
  wait_until_running_main(child);
  ASSERT_TRUE(child.running()) << describe(child.wait());
  child.signal(SIGTERM);
  const e2e::ProcessResult r = child.wait(300);
  e2e::expect_interrupted(r, SIGTERM);
  EXPECT_EQ(r.out, "") << "validate must not have finished";
}

TEST(Signal, SigintWhileRenderBuildsTheSceneLeavesNothing) {
  TempDir tmp;
  const std::string job = tmp.file("slow.toml");
  e2e::write_text(job, kSlowSceneJob);
  const fs::path out = tmp.path() / "out";
  e2e::Child child({"render", job, "-o", (out / "v.mp4").string(), "--quiet"}, tmp.path());
  wait_until_running_main(child);
  ASSERT_TRUE(child.running()) << describe(child.wait());
  child.signal(SIGINT);
  const e2e::ProcessResult r = child.wait(300);
  e2e::expect_interrupted(r, SIGINT);
  EXPECT_FALSE(fs::exists(out)) << "nothing may be created before the scene is built";
}

// 40k phyxels at fps 1: each frame is many substeps, so the render is inside the simulation
// (signals only set a flag there) when the signals arrive.
const std::string kLongFramesJob =
    test::falling_sphere_job("30.0", "0.005", "", "", test::sphere_view("64", "48", "1"));

TEST(Signal, SecondSignalEndsTheRunAtOnce) {
  TempDir tmp;
  const std::string job = tmp.file("long.toml");
  e2e::write_text(job, kLongFramesJob);
  const fs::path png = tmp.path() / "png";
  e2e::Child child({"render", job, "--png-dir", png.string(), "--quiet", "--threads", "1"},
                   tmp.path());
  ASSERT_TRUE(child.wait_until([&] { return !e2e::list_dir(png).empty(); }, 300))
      << describe(child.wait());
  // Two different signals are both delivered (two SIGINTs may merge into one pending signal):
  // the first only asks the stages to stop, the second must end pba in its handler.
  child.signal(SIGINT);
  child.signal(SIGTERM);
  const e2e::ProcessResult r = child.wait(child.elapsed() + 120);
  EXPECT_TRUE(r.exit_code == 128 + SIGTERM || r.exit_code == 128 + SIGINT) << describe(r);
  EXPECT_FALSE(r.killed) << describe(r);
  EXPECT_NE(r.err.find("interrupted again"), std::string::npos) << describe(r);
  EXPECT_EQ(e2e::join(e2e::partial_files(png)), "") << "temporary files left";
}

// llvmpipe aborts when it runs out of address space ("LLVM ERROR: Unable to allocate section
// memory"); here the abort is sent from outside, mid-render.
TEST(Signal, AbortInALibraryIsExitOneWithoutTemporaries) {
  if (test::kAddressSanitizer || test::kThreadSanitizer)
    GTEST_SKIP() << "sanitizer builds leave SIGABRT and SIGSEGV to the sanitizer";
  TempDir tmp;
  const std::string job = tmp.file("long.toml");
  e2e::write_text(job, kLongFramesJob);
  const fs::path out = tmp.path() / "out";
  e2e::Child child({"render", job, "-o", (out / "v.mp4").string(), "--quiet", "--threads", "1"},
                   tmp.path());
  ASSERT_TRUE(child.wait_until([&] { return !e2e::list_dir(out).empty(); }, 300))
      << describe(child.wait());
  child.signal(SIGABRT);
  const e2e::ProcessResult r = child.wait(child.elapsed() + 60);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_FALSE(r.killed) << describe(r);
  EXPECT_NE(r.err.find("internal error"), std::string::npos) << describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(out)), "") << "the temporary video must be removed";
}

const std::string kExportJob =
    test::falling_sphere_job("20.0", "0.02", "", "", "[render]\nfps = 30\n");

TEST(Signal, InterruptedExportSaysWhatStaysAndLeavesNoManifest) {
  TempDir tmp;
  const std::string job = tmp.file("export.toml");
  e2e::write_text(job, kExportJob);
  const fs::path dir = tmp.path() / "ply";
  e2e::Child child({"simulate", job, "--export", dir.string(), "--quiet", "--threads", "1"},
                   tmp.path());
  ASSERT_TRUE(child.wait_until([&] { return e2e::list_dir(dir).size() >= 3; }, 120))
      << describe(child.wait());
  child.signal(SIGINT);
  const e2e::ProcessResult r = child.wait(child.elapsed() + 60);
  EXPECT_EQ(r.exit_code, 128 + SIGINT) << describe(r);
  EXPECT_EQ(r.err.find("no output was left"), std::string::npos)
      << "complete frames stay: the message must say so\n"
      << describe(r);
  EXPECT_NE(r.err.find("frames stay in '" + dir.string() + "'"), std::string::npos) << describe(r);
  EXPECT_FALSE(fs::exists(dir / "phyxels.json")) << "an interrupted export has no manifest";
  EXPECT_EQ(e2e::join(e2e::partial_files(dir)), "") << "temporary files left";
}

}  // namespace
}  // namespace pba
