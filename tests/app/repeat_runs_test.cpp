// Running pba again into the same place: identical runs write identical videos (H.264 and
// FFV1/MKV, byte for byte), a shorter export into an export folder leaves only its own frames
// and a manifest, and temporaries left by processes that no longer run are cleared away.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <string>

#include "../pipeline/e2e_util.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::TempDir;
namespace fs = std::filesystem;

const std::string kSphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

// Renders `job` twice into `extension` files; the two must be the same bytes.
void expect_identical_videos(const TempDir& tmp, const std::string& job,
                             const std::string& extension) {
  std::string first;
  for (int run = 0; run < 2; ++run) {
    const std::string video = tmp.file("v" + std::to_string(run) + extension);
    const ProcessResult r =
        e2e::run_pba({"render", job, "-o", video, "--quiet", "--frames", "0:3"}, tmp.path());
    ASSERT_EQ(r.exit_code, 0) << describe(r);
    const std::string bytes = e2e::read_text(video);
    ASSERT_GT(bytes.size(), 100u);
    if (run == 0)
      first = bytes;
    else
      EXPECT_TRUE(bytes == first) << extension << ": two identical runs wrote different files ("
                                  << first.size() << " and " << bytes.size() << " bytes)";
  }
}

TEST(RepeatRuns, FfV1VideoIsBitExact) {
  TempDir tmp;
  const std::string job = tmp.file("ffv1.toml");
  e2e::write_text(job, e2e::read_text(kSphere) + "\n[output]\ncodec = \"ffv1\"\n");
  expect_identical_videos(tmp, job, ".mkv");
}

TEST(RepeatRuns, H264VideoIsBitExact) {
  TempDir tmp;
  expect_identical_videos(tmp, kSphere, ".mp4");
}

const char* kExportJob = R"(
[simulation]
duration = DURATION
[[object]]
shape = "sphere"
size = [0.1]
position = [0.0, 0.3, 0.0]
phyxel_spacing = 0.03
neighbors = 12
[object.material]
young = 5.0e4
[render]
fps = 30
)";

std::string export_job(const TempDir& tmp, const std::string& duration) {
  std::string text = kExportJob;
  text.replace(text.find("DURATION"), 8, duration);
  const std::string path = tmp.file("export_" + duration + ".toml");
  e2e::write_text(path, text);
  return path;
}

TEST(RepeatRuns, ShorterReExportLeavesOnlyItsFramesAndAManifest) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "ply";
  ProcessResult r = e2e::run_pba(
      {"simulate", export_job(tmp, "0.1"), "--export", dir.string(), "--quiet", "--threads", "1"},
      tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  ASSERT_TRUE(fs::exists(dir / "phyxels_00003.ply"));
  ASSERT_TRUE(fs::exists(dir / "phyxels.json")) << "a finished export writes its manifest";
  r = e2e::run_pba(
      {"simulate", export_job(tmp, "0.05"), "--export", dir.string(), "--quiet", "--threads", "1"},
      tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(dir)),
            "phyxels.json phyxels.ply.series phyxels_00000.ply phyxels_00001.ply phyxels_00002.ply")
      << "the first export's frame 3 must be gone";
  const std::string manifest = e2e::read_text((dir / "phyxels.json").string());
  EXPECT_NE(manifest.find("\"frames\": 3"), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\"fps\": 30"), std::string::npos) << manifest;
}

// The PID of a process that has ended (reaped), so nothing runs under it now.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(RepeatRuns, TemporariesOfEndedProcessesAreRemoved) {
  TempDir tmp;
  const fs::path png = tmp.path() / "png";
  fs::create_directories(png);
  const std::string stale = ".frame_00007.png.partial-" + std::to_string(dead_pid());
  const std::string live = ".frame_00008.png.partial-1";  // PID 1 always runs
  const std::string other = "notes.partial-12";           // not pba's name pattern
  for (const std::string& name : {stale, live, other}) e2e::write_text((png / name).string(), "x");
  const ProcessResult r = e2e::run_pba(
      {"render", kSphere, "--png-dir", png.string(), "--quiet", "--frames", "0:1"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_FALSE(fs::exists(png / stale)) << "a dead process's temporary must be removed";
  EXPECT_TRUE(fs::exists(png / live)) << "a running process's temporary must stay";
  EXPECT_TRUE(fs::exists(png / other));
  EXPECT_TRUE(fs::exists(png / "frame_00000.png"));
}

TEST(RepeatRuns, ExportTemporaryNamesArePerProcess) {
  // Another export writing frame 0 into the same folder has its own temporary file; this
  // export must neither overwrite it nor rename it into place.
  TempDir tmp;
  const fs::path dir = tmp.path() / "ply";
  fs::create_directories(dir);
  const fs::path others = dir / ".phyxels_00000.ply.partial-1";
  const fs::path old_style = dir / "phyxels_00000.ply.partial";
  e2e::write_text(others.string(), "another process's frame");
  e2e::write_text(old_style.string(), "another process's frame");
  const ProcessResult r = e2e::run_pba(
      {"simulate", export_job(tmp, "0.05"), "--export", dir.string(), "--quiet", "--threads", "1"},
      tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(e2e::read_text(others.string()), "another process's frame");
  EXPECT_EQ(e2e::read_text(old_style.string()), "another process's frame");
  EXPECT_EQ(e2e::read_text((dir / "phyxels_00000.ply").string()).rfind("ply\n", 0), 0u);
}

}  // namespace
}  // namespace pba
