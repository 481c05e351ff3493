// The command line's own messages: --version, unknown subcommands, bad option values, --frames,
// -o replacing the job's output, --no-clobber and the closing summary without a terminal.
#include <gtest/gtest.h>

#include <string>

#include "../pipeline/e2e_util.h"
#include "util/version.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::run_pba;
using e2e::TempDir;
namespace fs = std::filesystem;

const std::string kSphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

TEST(CliStrict, VersionAndOwnMessages) {
  TempDir tmp;
  ProcessResult r = run_pba({"--version"}, tmp.path());
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(r.out, std::string("pba ") + pba_version() + "\n");
  r = run_pba({"rendr", kSphere}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.err.rfind("pba: error: unknown subcommand 'rendr' (did you mean 'render'?)", 0), 0u)
      << describe(r);
  r = run_pba({"render", kSphere, "--threads", "abc"}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.err, "pba: error: --threads: expected a count >= 0, got 'abc'\n") << describe(r);
  r = run_pba({"render", kSphere, "--no-such-option"}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_EQ(r.err.rfind("pba: error: ", 0), 0u) << describe(r);
}

TEST(CliStrict, FramesAreCheckedAgainstTheJob) {
  TempDir tmp;
  for (const char* bad : {"0-2", "0:-5", "1:2:3", "0x10", "0:1000", "5"}) {
    const ProcessResult r =
        run_pba({"render", kSphere, "--png-dir", tmp.file("p"), "--frames", bad}, tmp.path());
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << describe(r);
    EXPECT_NE(r.err.find(std::string("--frames '") + bad + "'"), std::string::npos) << describe(r);
    const ProcessResult f =
        run_pba({"figure", kSphere, "-o", tmp.file("f.png"), "--frames", bad}, tmp.path());
    EXPECT_EQ(f.exit_code, 2) << bad << " (figure)\n" << describe(f);
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "p"));
  EXPECT_FALSE(fs::exists(tmp.path() / "f.png"));
}

TEST(CliStrict, DashOReplacesTheJobsOutputAndSummaryWithoutTerminal) {
  TempDir tmp;
  const std::string job = tmp.file("job.toml");
  e2e::write_text(
      job, e2e::read_text(kSphere) + "[output]\nvideo = \"/dev/null/x.mp4\"\nframes = \"png\"\n");
  ProcessResult r = run_pba({"render", job, "--frames", "0:2", "--quiet"}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("/dev/null/x.mp4"), std::string::npos) << describe(r);
  const std::string video = tmp.file("ok.mp4");
  r = run_pba({"render", job, "--frames", "0:2", "-o", video}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(fs::exists(video));
  EXPECT_FALSE(fs::exists(tmp.path() / "png")) << "-o replaces the job's outputs, frames too";
  // stderr is a pipe here: still one summary line naming frames, time and output.
  EXPECT_NE(r.err.find("pba: rendered 2 frames in "), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find(video), std::string::npos) << describe(r);
  // -n: refuses, and says which file.
  r = run_pba({"render", job, "--frames", "0:2", "-o", video, "-n", "--quiet"}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(video + ": exists, and --no-clobber"), std::string::npos) << describe(r);
}

}  // namespace
}  // namespace pba
