// Full disks and unwritable outputs through the binary: a write that fails (RLIMIT_FSIZE with
// SIGXFSZ ignored, so write() fails with EFBIG as on a full disk) is exit code 1 with the path
// and the OS error named, and leaves neither the requested file nor a temporary one; an
// unwritable directory is refused up front (exit 2).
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

#if defined(__SANITIZE_THREAD__)
constexpr bool kThreadSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr bool kThreadSanitizer = true;
#else
constexpr bool kThreadSanitizer = false;
#endif
#else
constexpr bool kThreadSanitizer = false;
#endif

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kThreadSanitizer)
      GTEST_SKIP()
          << "the ThreadSanitizer runtime dies of SIGBUS at start-up under a small "
             "RLIMIT_FSIZE (it maps files of its own); the ASan and normal builds run this";
    out_ = tmp_.path() / "out";
    capture_ = tmp_.path() / "capture";
    fs::create_directories(out_);
    fs::create_directories(capture_);
  }
  // Runs pba with every file it writes capped at `max_bytes` (stdout/stderr captures too,
  // which stay far smaller).
  ProcessResult run(const std::vector<std::string>& args, long long max_bytes) {
    std::vector<std::string> a = args;
    a.push_back("--quiet");
    return e2e::run_pba(a, capture_, {}, 120, e2e::ChildOptions{{}, max_bytes});
  }
  std::string left() const { return e2e::join(e2e::list_dir(out_)); }

  TempDir tmp_;
  fs::path out_, capture_;
};

TEST_F(FullDisk, VideoWriteFailsCleanly) {
  const std::string video = (out_ / "v.mp4").string();
  const ProcessResult r = run({"render", kSphere, "-o", video}, 2048);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find("v.mp4"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << describe(r);
  EXPECT_EQ(left(), "") << "no video and no temporary file may stay";
}

TEST_F(FullDisk, PngWriteFailsCleanly) {
  const std::string png = (out_ / "png").string();
  const ProcessResult r = run({"render", kSphere, "--png-dir", png}, 4096);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find("cannot write PNG '" + png + "/frame_00000.png': File too large"),
            std::string::npos)
      << describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(png)), "") << "no truncated or temporary PNG may stay";
}

TEST_F(FullDisk, StatsWriteFailsCleanly) {
  // The JSON (about 400 B) is far smaller than a stream buffer: the failure shows only when
  // it is flushed. 200 B still leave room for the message on the captured stderr.
  const std::string stats = (out_ / "s.json").string();
  const ProcessResult r = run({"simulate", kSphere, "--stats", stats, "--threads", "1"}, 200);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find(stats + ": writing the stats file failed: File too large"),
            std::string::npos)
      << describe(r);
  EXPECT_EQ(left(), "") << "no empty or temporary stats file may stay";
}

TEST_F(FullDisk, PhyxelExportFailsCleanly) {
  const std::string dir = (out_ / "ply").string();
  const ProcessResult r = run({"simulate", kSphere, "--export", dir, "--threads", "1"}, 2048);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find("phyxels_00000.ply: writing the phyxel export failed: File too large"),
            std::string::npos)
      << describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(dir)), "") << "no truncated or temporary export may stay";
}

TEST(UnwritableOutput, DirectoryWithoutWritePermissionIsRefusedUpFront) {
  if (::geteuid() == 0)
    GTEST_SKIP() << "running as root: permissions do not stop writing (paths under a regular "
                    "file are tested instead: OutputError.*, tests/jobs/bad/output_*)";
  TempDir tmp;
  const fs::path locked = tmp.path() / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  const std::string video = (locked / "v.mp4").string();
  const ProcessResult r = e2e::run_pba({"render", kSphere, "-o", video, "--quiet"}, tmp.path());
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(video), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("Permission denied"), std::string::npos) << describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(locked)), "");
}

}  // namespace
}  // namespace pba
