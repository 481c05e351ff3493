#include "video/video_encoder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "util/error.h"
#include "video/image_compare.h"
#include "video/video_probe.h"
#include "video_test_util.h"

extern "C" {
#include <libavutil/log.h>
}

namespace pba {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;

class VideoEncoderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { av_log_set_level(AV_LOG_ERROR); }  // x264 stats are noise here

  static void encode(const VideoSettings& s, int frames, bool smooth = true) {
    VideoEncoder enc(s);
    for (int t = 0; t < frames; ++t)
      enc.write(smooth ? test::smooth_frame(s.width, s.height, t)
                       : test::noise_frame(s.width, s.height, t));
    enc.finish();
  }
  VideoSettings settings(const std::string& name, const std::string& codec = "h264") const {
    VideoSettings s;
    s.path = dir_.file(name);
    s.width = 64;
    s.height = 48;
    s.fps = 30;
    s.codec = codec;
    s.preset = "veryfast";
    return s;
  }
  template <typename F>
  static std::string input_error_of(F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no InputError thrown";
    return "";
  }

  ScratchDir dir_;
};

// Top-level MP4 boxes in file order.
std::vector<std::string> mp4_boxes(const std::vector<char>& b) {
  std::vector<std::string> types;
  size_t pos = 0;
  while (pos + 8 <= b.size()) {
    auto byte = [&](size_t i) {
      return static_cast<std::uint64_t>(static_cast<unsigned char>(b[i]));
    };
    std::uint64_t size = byte(pos) << 24 | byte(pos + 1) << 16 | byte(pos + 2) << 8 | byte(pos + 3);
    types.emplace_back(&b[pos + 4], 4);
    if (size == 1 && pos + 16 <= b.size()) {  // 64-bit size follows the type
      size = 0;
      for (int i = 0; i < 8; ++i) size = size << 8 | byte(pos + 8 + i);
    }
    if (size < 8) break;
    pos += size;
  }
  return types;
}

TEST_F(VideoEncoderTest, H264MetadataDurationAndFaststart) {
  const VideoSettings s = settings("clip.mp4");
  encode(s, 30);
  const VideoInfo info = probe_video(s.path);
  EXPECT_EQ(info.frames, 30);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 48);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pixel_format, "yuv420p");
  EXPECT_EQ(info.color_space, "bt709");
  EXPECT_NEAR(info.duration_s, 1.0, 1e-6);

  const auto boxes = mp4_boxes(test::read_bytes(s.path));
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin()) << "moov must precede mdat (faststart)";
}

TEST_F(VideoEncoderTest, H264DurationAtOtherRates) {
  VideoSettings s = settings("clip24.mp4");
  s.fps = 24;
  encode(s, 12, true);
  EXPECT_NEAR(probe_video(s.path).duration_s, 0.5, 1e-6);
}

// Independent cross-check with the ffprobe CLI (not used by the library).
TEST_F(VideoEncoderTest, H264AgreesWithFfprobe) {
  if (std::system("ffprobe -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no ffprobe";
  const VideoSettings s = settings("cross.mp4");
  encode(s, 30);
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,pix_fmt,color_space,color_primaries,color_transfer,color_range:"
      "format=duration -of default=noprint_wrappers=1 '" +
      s.path + "'";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) out += buf;
  ASSERT_EQ(pclose(p), 0) << out;
  EXPECT_NE(out.find("nb_read_frames=30"), std::string::npos) << out;
  EXPECT_NE(out.find("pix_fmt=yuv420p"), std::string::npos) << out;
  EXPECT_NE(out.find("color_range=tv"), std::string::npos) << out;
  EXPECT_NE(out.find("color_space=bt709"), std::string::npos) << out;
  EXPECT_NE(out.find("color_primaries=bt709"), std::string::npos) << out;
  EXPECT_NE(out.find("color_transfer=bt709"), std::string::npos) << out;
  EXPECT_NE(out.find("duration=1.000000"), std::string::npos) << out;
}

TEST_F(VideoEncoderTest, H264DecodesCloseToSource) {
  const VideoSettings s = settings("psnr.mp4");
  encode(s, 30);
  const auto frames = decode_video_frames(s.path);
  ASSERT_EQ(frames.size(), 30u);
  for (int t = 0; t < 30; ++t) {
    const ImageDiff d = compare_images(frames[t], test::smooth_frame(64, 48, t), 2);
    EXPECT_GE(d.psnr_db, 35.0) << "frame " << t;
  }
}

// The BT.709 tags must match the matrix used: decoding with BT.601 would shift colours.
TEST_F(VideoEncoderTest, H264PreservesSaturatedColour) {
  VideoSettings s = settings("flat.mp4");
  VideoEncoder enc(s);
  Image red(64, 48);
  for (size_t i = 0; i < red.rgba.size(); i += 4) {
    red.rgba[i] = 200;
    red.rgba[i + 1] = 40;
    red.rgba[i + 2] = 60;
    red.rgba[i + 3] = 255;
  }
  for (int t = 0; t < 5; ++t) enc.write(red);
  enc.finish();
  const auto frames = decode_video_frames(s.path);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_LE(compare_images(frames[4], red, 0).max_abs_diff, 3);
}

TEST_F(VideoEncoderTest, Ffv1IsBitExact) {
  VideoSettings s = settings("lossless.mkv", "ffv1");
  s.width = 65;  // odd sizes are fine for RGB
  s.height = 47;
  encode(s, 10, false);
  const VideoInfo info = probe_video(s.path);
  EXPECT_EQ(info.codec, "ffv1");
  EXPECT_EQ(info.pixel_format, "bgr0");
  EXPECT_EQ(info.color_space, "gbr");
  EXPECT_EQ(info.frames, 10);
  EXPECT_EQ(info.width, 65);
  EXPECT_EQ(info.height, 47);
  EXPECT_NEAR(info.duration_s, 10.0 / 30.0, 1e-3);  // Matroska stores milliseconds
  const auto frames = decode_video_frames(s.path);
  ASSERT_EQ(frames.size(), 10u);
  for (int t = 0; t < 10; ++t) {
    const Image src = test::noise_frame(65, 47, t);
    EXPECT_EQ(frames[t].width, 65);
    EXPECT_EQ(frames[t].height, 47);
    EXPECT_TRUE(frames[t].rgba == src.rgba) << "frame " << t;
  }
}

TEST_F(VideoEncoderTest, OddSizeWithH264IsInputError) {
  VideoSettings s = settings("odd.mp4");
  s.width = 65;
  const std::string msg = input_error_of([&] { VideoEncoder e(s); });
  EXPECT_NE(msg.find("even"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(s.path));
}

TEST_F(VideoEncoderTest, UnknownCodecListsAllowed) {
  const std::string msg = input_error_of([&] { VideoEncoder e(settings("x.mp4", "vp9")); });
  EXPECT_NE(msg.find("vp9"), std::string::npos) << msg;
  EXPECT_NE(msg.find("h264"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ffv1"), std::string::npos) << msg;
}

TEST_F(VideoEncoderTest, ExtensionMustFitCodec) {
  EXPECT_THROW(VideoEncoder(settings("x.mkv", "h264")), InputError);
  EXPECT_THROW(VideoEncoder(settings("x.mp4", "ffv1")), InputError);
  EXPECT_THROW(VideoEncoder(settings("x", "h264")), InputError);
  EXPECT_NO_THROW(VideoEncoder(settings("UPPER.MP4", "h264")));
}

TEST_F(VideoEncoderTest, BadSettingsAreInputErrors) {
  VideoSettings s = settings("bad.mp4");
  s.preset = "warp";
  EXPECT_THROW(VideoEncoder{s}, InputError);
  s = settings("bad.mp4");
  s.crf = 60;
  EXPECT_THROW(VideoEncoder{s}, InputError);
  s = settings("bad.mp4");
  s.fps = 0;
  EXPECT_THROW(VideoEncoder{s}, InputError);
  s = settings("bad.mp4");
  s.height = 0;
  EXPECT_THROW(VideoEncoder{s}, InputError);
  EXPECT_TRUE(fs::is_empty(dir_.path()));
}

TEST_F(VideoEncoderTest, UnwritableDirectoryIsInputError) {
  const std::string regular = dir_.file("plain.txt");
  std::fclose(std::fopen(regular.c_str(), "w"));
  VideoSettings s = settings("unused.mp4");
  s.path = regular + "/clip.mp4";  // a directory that is a regular file
  std::string msg = input_error_of([&] { VideoEncoder e(s); });
  EXPECT_NE(msg.find(s.path), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(s.path));

  s.path = "/proc/pba_video_test_clip.mp4";  // exists, but nothing can be created in it
  msg = input_error_of([&] { VideoEncoder e(s); });
  EXPECT_NE(msg.find(s.path), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(s.path));

  s.path = dir_.file("missing/clip.mp4");
  EXPECT_THROW(VideoEncoder{s}, InputError);

  fs::create_directory(dir_.file("taken.mp4"));
  s.path = dir_.file("taken.mp4");  // renaming onto a directory would fail at finish()
  EXPECT_THROW(VideoEncoder{s}, InputError);
}

TEST_F(VideoEncoderTest, DestroyedWithoutFinishLeavesNothing) {
  const VideoSettings s = settings("aborted.mp4");
  std::string temp;
  {
    VideoEncoder enc(s);
    temp = enc.temporary_path();
    for (int t = 0; t < 5; ++t) enc.write(test::smooth_frame(64, 48, t));
    EXPECT_TRUE(fs::exists(temp));
    EXPECT_FALSE(fs::exists(s.path));
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(s.path));
  EXPECT_TRUE(fs::is_empty(dir_.path()));
}

TEST_F(VideoEncoderTest, FinishRenamesTemporary) {
  const VideoSettings s = settings("done.mp4");
  VideoEncoder enc(s);
  const std::string temp = enc.temporary_path();
  EXPECT_EQ(fs::path(temp).parent_path(), fs::path(s.path).parent_path());
  EXPECT_EQ(fs::path(temp).filename().string().rfind(".done.mp4.partial-", 0), 0u) << temp;
  for (int t = 0; t < 3; ++t) enc.write(test::smooth_frame(64, 48, t));
  enc.finish();
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_TRUE(fs::exists(s.path));
  EXPECT_EQ(probe_video(s.path).frames, 3);
  EXPECT_THROW(enc.write(test::smooth_frame(64, 48, 0)), InternalError);
  EXPECT_THROW(enc.finish(), InternalError);
}

TEST_F(VideoEncoderTest, MovedEncoderKeepsItsFile) {
  const VideoSettings s = settings("moved.mp4");
  VideoEncoder a(s);
  a.write(test::smooth_frame(64, 48, 0));
  VideoEncoder b(std::move(a));
  b.write(test::smooth_frame(64, 48, 1));
  b.finish();
  EXPECT_EQ(probe_video(s.path).frames, 2);
}

TEST_F(VideoEncoderTest, ExistingFileIsReplacedOnlyOnFinish) {
  const VideoSettings s = settings("replace.mp4");
  encode(s, 3);
  {
    VideoEncoder enc(s);
    enc.write(test::smooth_frame(64, 48, 0));
  }  // abandoned: the old video must survive
  EXPECT_EQ(probe_video(s.path).frames, 3);
  encode(s, 4);
  EXPECT_EQ(probe_video(s.path).frames, 4);
}

TEST_F(VideoEncoderTest, WrongFrameSizeIsInputError) {
  VideoEncoder enc(settings("size.mp4"));
  EXPECT_THROW(enc.write(test::smooth_frame(32, 48, 0)), InputError);
  enc.write(test::smooth_frame(64, 48, 0));  // still usable
  enc.finish();
}

TEST_F(VideoEncoderTest, ExplicitThreadCounts) {
  for (int threads : {1, 2}) {
    VideoSettings s = settings("t" + std::to_string(threads) + ".mp4");
    s.threads = threads;
    encode(s, 5);
    EXPECT_EQ(probe_video(s.path).frames, 5);
  }
}

TEST(VideoProbe, AvailableEncoders) {
  const auto names = available_encoders();
  EXPECT_NE(std::find(names.begin(), names.end(), "h264"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "ffv1"), names.end());
}

TEST(VideoProbe, MissingOrGarbageFileIsInputError) {
  ScratchDir dir;
  EXPECT_THROW(probe_video(dir.file("none.mp4")), InputError);
  const std::string junk = dir.file("junk.mp4");
  FILE* f = std::fopen(junk.c_str(), "wb");
  std::fputs("this is not a video file at all", f);
  std::fclose(f);
  EXPECT_THROW(probe_video(junk), InputError);
  EXPECT_THROW(decode_video_frames(junk), InputError);
}

}  // namespace
}  // namespace pba
