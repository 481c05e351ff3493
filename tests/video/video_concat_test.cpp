// A clip rendered in pieces from its cache and joined (pba render-pieces, pba concat) decodes to
// exactly the frames of the same clip rendered in one go, on any number of cores; pieces that do
// not fit together are refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <thread>

#include "../pipeline/e2e_util.h"
#include "video/video_probe.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::run_pba;
using e2e::TempDir;

const std::string kTiny = e2e::source_dir() + "/tests/slurm/tiny_drop.toml";

void expect_same_frames(const std::string& a, const std::string& b) {
  const std::vector<Image> fa = decode_video_frames(a), fb = decode_video_frames(b);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    ASSERT_EQ(fa[i].width, fb[i].width);
    EXPECT_TRUE(fa[i].rgba == fb[i].rgba) << "frame " << i << " differs";
  }
}

TEST(Concat, PiecesJoinToTheFramesOfOneRender) {
  TempDir tmp;
  ProcessResult r = run_pba({"render", kTiny, "-o", tmp.file("single.mp4"), "--quiet"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  // No cache yet: render-pieces simulates it first, then 3 pieces of 2-3 frames each.
  r = run_pba({"render-pieces", kTiny, "--cache", tmp.file("cache"), "--pieces", "3", "-o",
               tmp.file("joined.mp4"), "--jobs", "2"},
              tmp.path(), {}, 300);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(probe_video(tmp.file("joined.mp4")).frames, 7);
  EXPECT_EQ(probe_video(tmp.file("joined.mp4.pieces/piece_0001.mkv")).codec, "ffv1");
  expect_same_frames(tmp.file("single.mp4"), tmp.file("joined.mp4"));
  // The same encoder with the same settings and threads: the same file, too.
  EXPECT_EQ(e2e::read_text(tmp.file("single.mp4")), e2e::read_text(tmp.file("joined.mp4")));

  // pba concat by hand, into a lossless file: the frames of the pieces, in order.
  r = run_pba({"concat", tmp.file("joined.mp4.pieces/piece_0000.mkv"),
               tmp.file("joined.mp4.pieces/piece_0001.mkv"),
               tmp.file("joined.mp4.pieces/piece_0002.mkv"), "-o", tmp.file("joined.mkv")},
              tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  r = run_pba({"render", kTiny, "--from-cache", tmp.file("cache"), "-o", tmp.file("single.mkv"),
               "--set", "output.codec=ffv1", "--quiet"},
              tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  expect_same_frames(tmp.file("single.mkv"), tmp.file("joined.mkv"));
}

// What lets a concat on a cluster node equal a render on a workstation: x264's output depends
// on its thread count, so the encoder's is fixed, not one per core. One visible core (taskset)
// and all of them give the same bytes (with one thread per core they differed on 2 cores).
TEST(Concat, VideoBytesDoNotDependOnTheCores) {
  if (std::thread::hardware_concurrency() < 2 || std::system("taskset -c 0 true") != 0)
    GTEST_SKIP() << "needs 2 cores and taskset";
  TempDir tmp;
  const std::string job = e2e::source_dir() + "/tests/golden/sphere_drop.toml";
  const std::string all = tmp.file("all.mp4"), one = tmp.file("one.mp4");
  const ProcessResult r = run_pba({"render", job, "-o", all, "--quiet"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string cmd =
      "taskset -c 0 '" + e2e::pba_binary() + "' render '" + job + "' -o '" + one + "' --quiet";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(e2e::read_text(all), e2e::read_text(one));
}

TEST(Concat, RefusesPiecesThatDoNotFit) {
  TempDir tmp;
  for (const char* w : {"64", "80"}) {
    const ProcessResult r = run_pba(
        {"render", kTiny, "--frames", "0:2", "-o", tmp.file(std::string("w") + w + ".mkv"), "--set",
         "output.codec=ffv1", "--set", std::string("render.width=") + w, "--quiet"},
        tmp.path());
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
  ProcessResult r = run_pba(
      {"concat", tmp.file("w64.mkv"), tmp.file("w80.mkv"), "-o", tmp.file("x.mp4")}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("w80.mkv: 80x48"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("x.mp4")));
  r = run_pba({"concat", tmp.file("none.mkv"), "-o", tmp.file("x.mp4")}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("none.mkv"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace pba
