// Video output of whole renders, read back with libavformat/libavcodec: H.264 MP4 metadata
// (frame count, size, pix_fmt, duration) for full and --frames renders, and a lossless
// FFV1/MKV render whose decoded frames equal the PNG frames of the same render bit for bit.
#include <gtest/gtest.h>

#include <string>

#include "e2e_util.h"
#include "job/job_parser.h"
#include "video/png_io.h"
#include "video/video_probe.h"

namespace pba {
namespace {

using e2e::TempDir;

// A small ball dropping onto the ground; 9 frames at 24 fps (duration 1/3 s).
std::string small_job(const std::string& codec) {
  return "[simulation]\nduration = 0.3333\n"
         "[[object]]\nshape = \"sphere\"\nsize = [0.08]\nposition = [0.0, 0.12, 0.0]\n"
         "phyxel_spacing = 0.025\nneighbors = 12\ncolor = [0.3, 0.5, 0.8]\n"
         "[object.material]\nyoung = 3.0e4\ndamping = 0.0\n"
         "[[collider]]\ntype = \"plane\"\n"
         "[camera]\nposition = [0.0, 0.25, 0.6]\ntarget = [0.0, 0.08, 0.0]\n"
         "[render]\nwidth = 96\nheight = 64\nfps = 24\n"
         "[output]\ncodec = \"" +
         codec + "\"\npreset = \"ultrafast\"\n";
}
constexpr int kFrames = 9, kFps = 24, kWidth = 96, kHeight = 64;

std::string write_job(const TempDir& tmp, const std::string& codec) {
  const std::string path = tmp.file("job_" + codec + ".toml");
  e2e::write_text(path, small_job(codec));
  EXPECT_EQ(load_job(path).frame_count(), kFrames);
  return path;
}

void expect_h264(const VideoInfo& v, int frames) {
  EXPECT_EQ(v.frames, frames);
  EXPECT_EQ(v.width, kWidth);
  EXPECT_EQ(v.height, kHeight);
  EXPECT_EQ(v.codec, "h264");
  EXPECT_EQ(v.pixel_format, "yuv420p");
  EXPECT_NEAR(v.duration_s, static_cast<double>(frames) / kFps, 1e-3);
}

TEST(VideoOutput, H264FullAndFrameRange) {
  TempDir tmp;
  const std::string job = write_job(tmp, "h264");
  const std::string full = tmp.file("full.mp4"), part = tmp.file("part.mp4");
  const e2e::ProcessResult a = e2e::run_pba({"render", job, "-o", full, "--quiet"}, tmp.path());
  ASSERT_EQ(a.exit_code, 0) << e2e::describe(a);
  expect_h264(probe_video(full), kFrames);

  const e2e::ProcessResult b =
      e2e::run_pba({"render", job, "-o", part, "--frames", "2:5", "--quiet"}, tmp.path());
  ASSERT_EQ(b.exit_code, 0) << e2e::describe(b);
  expect_h264(probe_video(part), 3);
  EXPECT_EQ(decode_video_frames(part).size(), 3u);
  // No temporary file is left next to the videos.
  for (const std::string& f : e2e::list_dir(tmp.path()))
    EXPECT_EQ(f.find(".partial"), std::string::npos) << f;
}

TEST(VideoOutput, Ffv1FramesEqualPngFrames) {
  TempDir tmp;
  const std::string job = write_job(tmp, "ffv1");
  const std::string mkv = tmp.file("out.mkv");
  const e2e::ProcessResult r =
      e2e::run_pba({"render", job, "-o", mkv, "--png-dir", tmp.file("png"), "--quiet"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << e2e::describe(r);
  const VideoInfo info = probe_video(mkv);
  EXPECT_EQ(info.codec, "ffv1");
  EXPECT_EQ(info.frames, kFrames);
  EXPECT_EQ(info.width, kWidth);
  EXPECT_EQ(info.height, kHeight);

  const std::vector<Image> decoded = decode_video_frames(mkv);
  ASSERT_EQ(decoded.size(), static_cast<std::size_t>(kFrames));
  const std::vector<std::string> pngs = e2e::list_dir(tmp.path() / "png");
  ASSERT_EQ(pngs.size(), static_cast<std::size_t>(kFrames)) << e2e::join(pngs);
  for (int k = 0; k < kFrames; ++k) {
    const Image png = read_png(tmp.file("png/" + pngs[k]));
    ASSERT_EQ(decoded[k].width, png.width);
    ASSERT_EQ(decoded[k].height, png.height);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < png.rgba.size(); ++i)
      differing += i % 4 != 3 && png.rgba[i] != decoded[k].rgba[i];  // RGB; video has no alpha
    EXPECT_EQ(differing, 0u) << "frame " << k << ": decoded video differs from " << pngs[k];
  }
  // The frames are not all the same picture, so matching them by index means something.
  EXPECT_NE(decoded.front().rgba, decoded.back().rgba);
}

}  // namespace
}  // namespace pba
