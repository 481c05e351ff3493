// The simulation cache: render --from-cache writes the very PNG bytes of a direct render (also
// at another size and camera), figure --from-cache the very figure; a cache of other physics,
// an incomplete, damaged or foreign one is refused with a message that says which.
#include "pipeline/sim_cache.h"

#include <gtest/gtest.h>

#include <string>

#include "e2e_util.h"
#include "job/job_parser.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::run_pba;
using e2e::TempDir;
namespace fs = std::filesystem;

const std::string kSphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

using e2e::expect_same_files;

ProcessResult pba(std::vector<std::string> args, const TempDir& tmp) {
  args.push_back("--quiet");
  return run_pba(args, tmp.path());
}

class SimCache : public ::testing::Test {
 protected:
  void SetUp() override {
    cache_ = tmp_.file("cache");
    const ProcessResult r = pba({"simulate", kSphere, "--cache", cache_}, tmp_);
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
  TempDir tmp_;
  std::string cache_;
};

TEST_F(SimCache, RenderFromCacheIsByteIdenticalToADirectRender) {
  ProcessResult r = pba({"render", kSphere, "--png-dir", tmp_.file("direct")}, tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  r = pba({"render", kSphere, "--from-cache", cache_, "--png-dir", tmp_.file("cached")}, tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  expect_same_files(tmp_.path() / "direct", tmp_.path() / "cached");

  // Another size, camera and light: still the bytes of a direct render with the same keys.
  const std::vector<std::string> look = {"--set", "render.width=96",
                                         "--set", "render.height=64",
                                         "--set", "camera.position=[0.3, 0.4, 0.6]",
                                         "--set", "render.background=[1, 1, 1]"};
  std::vector<std::string> direct = {"render",   kSphere, "--png-dir", tmp_.file("direct2"),
                                     "--frames", "1:4"};
  direct.insert(direct.end(), look.begin(), look.end());
  r = pba(direct, tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  std::vector<std::string> cached = {"render",   kSphere,     "--from-cache",
                                     cache_,     "--png-dir", tmp_.file("cached2"),
                                     "--frames", "1:4"};
  cached.insert(cached.end(), look.begin(), look.end());
  r = pba(cached, tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  expect_same_files(tmp_.path() / "direct2", tmp_.path() / "cached2");
  EXPECT_EQ(e2e::list_dir(tmp_.path() / "cached2").size(), 3u);

  // render --cache keeps the frames it renders: a cache like simulate's.
  const std::string rc = tmp_.file("render_cache");
  r = pba({"render", kSphere, "--png-dir", tmp_.file("direct3"), "--cache", rc}, tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  r = pba({"render", kSphere, "--from-cache", rc, "--png-dir", tmp_.file("cached3")}, tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  expect_same_files(tmp_.path() / "direct3", tmp_.path() / "cached3");
  expect_same_files(tmp_.path() / "direct", tmp_.path() / "cached3");
}

TEST_F(SimCache, FigureFromCacheIsByteIdentical) {
  ProcessResult r =
      pba({"figure", kSphere, "--frames", "0,2,4", "-o", tmp_.file("direct.png")}, tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  r = pba({"figure", kSphere, "--frames", "0,2,4", "--from-cache", cache_, "-o",
           tmp_.file("cached.png")},
          tmp_);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(e2e::read_text(tmp_.file("direct.png")) == e2e::read_text(tmp_.file("cached.png")));
  r = pba({"figure", kSphere, "--at", "0.05", "--from-cache", cache_, "-o", tmp_.file("x.png")},
          tmp_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("not a frame time"), std::string::npos) << describe(r);
}

TEST_F(SimCache, OtherPhysicsIsRefusedNamingTheKey) {
  ProcessResult r = pba({"render", kSphere, "--from-cache", cache_, "--png-dir", tmp_.file("p"),
                         "--set", "object[0].material.young=6e4"},
                        tmp_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("object[0].material.young is 50000 in the cache, 60000 in"),
            std::string::npos)
      << describe(r);
  r = pba({"render", kSphere, "--from-cache", cache_, "--png-dir", tmp_.file("p"), "--set",
           "simulation.cfl=0.4"},
          tmp_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("simulation.cfl is 0.4 in"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("not set in the cache"), std::string::npos) << describe(r);
  EXPECT_FALSE(fs::exists(tmp_.path() / "p"));
}

TEST_F(SimCache, IncompleteDamagedAndForeignCachesAreRefused) {
  const auto render_from = [&](const std::string& dir) {
    return pba({"render", kSphere, "--from-cache", dir, "--png-dir", tmp_.file("p")}, tmp_);
  };
  // Damaged: one byte of one frame changed.
  const std::string frame = cache_frame_path(cache_, 2);
  std::string bytes = e2e::read_text(frame);
  bytes[bytes.size() / 2] ^= 1;
  e2e::write_text(frame, bytes);
  ProcessResult r = render_from(cache_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("frame_00002.pbac: does not match"), std::string::npos) << describe(r);
  // Incomplete: no manifest (the simulation was stopped).
  fs::remove(fs::path(cache_) / "manifest.txt");
  r = render_from(cache_);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("incomplete cache"), std::string::npos) << describe(r);
  // Foreign: a directory of something else.
  fs::create_directories(tmp_.path() / "other");
  e2e::write_text(tmp_.file("other/manifest.txt"), "hello\n");
  r = render_from(tmp_.file("other"));
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("not a pba cache"), std::string::npos) << describe(r);
  EXPECT_FALSE(fs::exists(tmp_.path() / "p"));
}

// Frames round-trip exactly, with the colour palette and without (more than 65535 colours).
TEST(SimCacheFormat, FramesRoundTripBitForBit) {
  TempDir tmp;
  const JobSpec job = parse_job("[[object]]\n", "job.toml");
  CacheWriter w(tmp.file("c"), job, -0.25);
  CachedFrame few{0, 0.0, {}}, many{1, 1.0 / 30, {}};
  for (int i = 0; i < 70000; ++i) {
    const float f = static_cast<float>(i);
    for (CachedFrame* c : {&few, &many}) {
      c->splats.centers.push_back({f, -f, 0.1f * f});
      c->splats.axis_u.push_back({1e-3f * f, 0, 0});
      c->splats.axis_v.push_back({0, 1e-3f, f});
    }
    few.splats.colors.push_back({0.5f, 0.25f, i % 3 ? 0.1f : 0.2f});
    many.splats.colors.push_back({f / 70000, 0, 1});
  }
  many.splats.sphere_centers = {{1, 2, 3}};
  many.splats.sphere_colors = {{0.1f, 0.2f, 0.3f}};
  many.splats.sphere_radii = {0.01f};
  w.write(few);
  w.write(many);
  w.finish();
  const CacheReader r(tmp.file("c"), job);
  EXPECT_EQ(r.frames(), (std::vector<int>{0, 1}));
  EXPECT_EQ(r.ground_y(), -0.25);
  for (const CachedFrame* c : {&few, &many}) {
    const CachedFrame back = r.read(c->frame);
    EXPECT_EQ(back.time, c->time);
    EXPECT_TRUE(back.splats.centers == c->splats.centers);
    EXPECT_TRUE(back.splats.axis_u == c->splats.axis_u);
    EXPECT_TRUE(back.splats.axis_v == c->splats.axis_v);
    EXPECT_TRUE(back.splats.colors == c->splats.colors);
    EXPECT_TRUE(back.splats.sphere_centers == c->splats.sphere_centers);
    EXPECT_TRUE(back.splats.sphere_radii == c->splats.sphere_radii);
  }
  // The palette keeps the frame with few colours at 38 bytes a splat.
  EXPECT_LT(fs::file_size(cache_frame_path(tmp.file("c"), 0)), 70000u * 38 + 200);
}

}  // namespace
}  // namespace pba
