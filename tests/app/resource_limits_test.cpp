// Full disks, resource limits and unwritable outputs through the binary: a write that fails
// (RLIMIT_FSIZE, with SIGXFSZ ignored by the caller or not: pba ignores it itself, so write()
// fails with EFBIG as on a full disk; a tiny tmpfs that is full or has no inodes left) is exit
// code 1 with the path and the OS error named, and leaves neither the requested file nor a
// temporary one; an address-space limit (RLIMIT_AS) or an open-file limit (RLIMIT_NOFILE) ends
// in exit 0, 1 or 2 with a message, never a crash, and leaves no temporary file; an unwritable
// directory is refused up front (exit 2).
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include <string>

#include "../pipeline/e2e_util.h"
#include "sanitizer_build.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::TempDir;
namespace fs = std::filesystem;

const std::string kSphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

using test::kAddressSanitizer;
using test::kThreadSanitizer;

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
  ProcessResult run(const std::vector<std::string>& args, long long max_bytes,
                    bool ignore_sigxfsz = true) {
    std::vector<std::string> a = args;
    a.push_back("--quiet");
    e2e::ChildOptions options;
    options.max_file_bytes = max_bytes;
    options.ignore_sigxfsz = ignore_sigxfsz;
    return e2e::run_pba(a, capture_, {}, 120, options);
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

// Without SIG_IGN from the caller, the first write past the limit raises SIGXFSZ, whose default
// action kills the process (exit 153) with the temporary file left behind.
TEST_F(FullDisk, SigxfszDoesNotKillAnyOutput) {
  const std::string ffv1 = (capture_ / "ffv1.toml").string();
  e2e::write_text(ffv1, e2e::read_text(kSphere) + "\n[output]\ncodec = \"ffv1\"\n");
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"mp4", {"render", kSphere, "-o", (out_ / "v.mp4").string()}},
      {"mkv", {"render", ffv1, "-o", (out_ / "v.mkv").string()}},
      {"png", {"render", kSphere, "--png-dir", (out_ / "png").string()}},
      {"export", {"simulate", kSphere, "--export", (out_ / "ply").string(), "--threads", "1"}}};
  for (const auto& [name, args] : cases) {
    // The mp4 of this job is 3.5 kB; libpng names no OS error for a write it cannot finish.
    const ProcessResult r = run(args, name == "mp4" ? 2048 : 4096, /*ignore_sigxfsz=*/false);
    EXPECT_EQ(r.exit_code, 1) << name << "\n" << describe(r);
    EXPECT_FALSE(r.killed) << name << "\n" << describe(r);
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << name << "\n" << describe(r);
    for (const std::string& dir : {out_.string(), (out_ / "png").string(), (out_ / "ply").string()})
      for (const std::string& f : e2e::list_dir(dir))
        EXPECT_EQ(f.find(".partial"), std::string::npos) << name << ": left " << dir << "/" << f;
  }
}

// The address space this (test) process maps, which links the same libraries as pba.
long long mapped_bytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long long kib = 0;
  while (in >> key)
    if (key == "VmSize:" && in >> kib) return kib * 1024;
  return 0;
}

TEST(ResourceLimits, AddressSpaceLimitNeverCrashesOrLeavesTemporaries) {
  if (kThreadSanitizer) GTEST_SKIP() << "ThreadSanitizer reserves terabytes of address space";
  if (kAddressSanitizer) GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space";
  // From just above what the libraries take (below that the dynamic loader itself fails) to
  // enough: each limit ends in success, a refusal (exit 2, the estimate names RLIMIT_AS) or a
  // clean internal error (exit 1), never SIGSEGV or abort (llvmpipe), and leaves no temporary.
  TempDir tmp;
  const long long base = mapped_bytes();
  ASSERT_GT(base, 0);
  for (const long long extra_mib : {40, 80, 120, 160, 240, 400}) {
    const fs::path out = tmp.path() / ("out_" + std::to_string(extra_mib));
    fs::create_directories(out);
    e2e::ChildOptions options;
    options.max_address_bytes = base + (extra_mib << 20);
    const ProcessResult r =
        e2e::run_pba({"render", kSphere, "-o", (out / "v.mp4").string(), "--quiet"}, tmp.path(), {},
                     120, options);
    const std::string what = "limit +" + std::to_string(extra_mib) + " MiB\n" + describe(r);
    EXPECT_FALSE(r.killed) << what;
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 2) << what;
    if (r.exit_code == 2) {
      EXPECT_NE(r.err.find("RLIMIT_AS"), std::string::npos) << what;
    }
    if (r.exit_code != 0) {
      EXPECT_NE(r.err.find("pba: "), std::string::npos) << what;
    }
    for (const std::string& f : e2e::list_dir(out))
      EXPECT_TRUE(f == "v.mp4" && r.exit_code == 0) << "left " << f << "; " << what;
  }
}

TEST(ResourceLimits, AddressSpaceBelowTheEstimateIsRefusedWithTheEstimate) {
  if (kThreadSanitizer) GTEST_SKIP() << "ThreadSanitizer reserves terabytes of address space";
  if (kAddressSanitizer) GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space";
  // 100 MiB above the libraries, 300k phyxels (about 280 MiB): what the process maps already
  // must count, or the check would pass and the run fail later.
  TempDir tmp;
  const std::string job = tmp.file("big.toml");
  e2e::write_text(job, "[[object]]\nshape = \"sphere\"\nsize = [0.1]\nphyxel_spacing = 0.0025\n");
  e2e::ChildOptions options;
  options.max_address_bytes = mapped_bytes() + (100ll << 20);
  const ProcessResult r = e2e::run_pba({"validate", job}, tmp.path(), {}, 120, options);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("RLIMIT_AS less the address space in use"), std::string::npos)
      << describe(r);
}

TEST(ResourceLimits, OpenFileLimitEndsCleanly) {
  // stdin, stdout, stderr and a handful more: libraries, the GL context, the encoder and the
  // outputs need descriptors; whatever fails must fail cleanly.
  TempDir tmp;
  for (const long long files : {8, 12, 16, 24}) {
    const fs::path out = tmp.path() / ("out_" + std::to_string(files));
    fs::create_directories(out);
    e2e::ChildOptions options;
    options.max_open_files = files;
    const ProcessResult r = e2e::run_pba({"render", kSphere, "-o", (out / "v.mp4").string(),
                                          "--png-dir", (out / "png").string(), "--quiet"},
                                         tmp.path(), {}, 120, options);
    const std::string what = std::to_string(files) + " files\n" + describe(r);
    EXPECT_FALSE(r.killed) << what;
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 2) << what;
    for (const std::string& dir : {out.string(), (out / "png").string()})
      for (const std::string& f : e2e::list_dir(dir))
        EXPECT_EQ(f.find(".partial"), std::string::npos) << "left " << f << "; " << what;
  }
}

// A tmpfs of a few KiB or inodes mounted for the test (needs CAP_SYS_ADMIN: root outside a
// container, or a privileged one; skipped otherwise).
class TinyFilesystem : public ::testing::Test {
 protected:
  void mount_tmpfs(const std::string& options) {
    mnt_ = tmp_.path() / "mnt";
    fs::create_directories(mnt_);
    if (::mount("tmpfs", mnt_.c_str(), "tmpfs", 0, options.c_str()) != 0)
      GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno)
                   << "; needs root with CAP_SYS_ADMIN): full-disk and inode tests skipped; "
                      "RLIMIT_FSIZE covers failed writes (FullDisk.*)";
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount2(mnt_.c_str(), MNT_DETACH);
  }
  ProcessResult run(const std::vector<std::string>& args) {
    std::vector<std::string> a = args;
    a.push_back("--quiet");
    return e2e::run_pba(a, tmp_.path());
  }
  std::string left() const { return e2e::join(e2e::list_dir(mnt_)); }

  TempDir tmp_;
  fs::path mnt_;
  bool mounted_ = false;
};

TEST_F(TinyFilesystem, FullDiskWhenTheEncoderOpensLeavesNoTemporary) {
  mount_tmpfs("size=256k");
  if (!mounted_) return;
  {
    std::ofstream filler(mnt_ / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size()) && filler.flush()) {
    }
  }
  for (const std::string name : {"v.mp4", "png"}) {
    const ProcessResult r =
        name == "v.mp4" ? run({"render", kSphere, "-o", (mnt_ / name).string()})
                        : run({"render", kSphere, "--png-dir", mnt_.string(), "--frames", "0:1"});
    EXPECT_EQ(r.exit_code, 1) << name << "\n" << describe(r);
    if (name == "v.mp4") {  // libpng says only "Write Error"
      EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << describe(r);
    }
    EXPECT_EQ(left(), "filler") << name << ": no 0-byte temporary may stay";
  }
}

TEST_F(TinyFilesystem, NoInodesLeftIsExitOne) {
  mount_tmpfs("size=1m,nr_inodes=4");
  if (!mounted_) return;
  for (int i = 0; std::ofstream(mnt_ / ("f" + std::to_string(i))) && i < 16; ++i) {
  }
  const std::string before = left();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"render", kSphere, "--png-dir", (mnt_ / "png").string()},
           {"render", kSphere, "-o", (mnt_ / "v.mp4").string()},
           {"simulate", kSphere, "--export", mnt_.string()}}) {
    const ProcessResult r = run(args);
    EXPECT_EQ(r.exit_code, 1) << "the README: a full disk is exit 1\n" << describe(r);
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << describe(r);
    EXPECT_EQ(left(), before);
  }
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
