// Reads videos back with libavformat/libavcodec: metadata for tests and `pba info`, and the
// decoded frames for lossless round-trip tests.
#pragma once

#include <cstddef>  // util/image.h uses size_t without including it
#include <string>
#include <vector>

#include "util/image.h"

namespace pba {

struct VideoInfo {
  int frames = 0;  // counted by decoding every frame
  int width = 0, height = 0;
  std::string codec;         // "h264", "ffv1", ...
  std::string pixel_format;  // "yuv420p", "bgr0", ...
  double duration_s = 0;     // of the video stream, else of the container
  std::string color_space;   // "bt709", "gbr" (RGB), "unknown"
};

// InputError naming the file if it cannot be opened or has no video stream.
VideoInfo probe_video(const std::string& path);

// Every frame of the first video stream as RGBA8 (alpha 255), in presentation order.
// YUV is converted with the matrix and range the stream is tagged with (BT.601 if untagged).
std::vector<Image> decode_video_frames(const std::string& path);

// The VideoSettings::codec names ("h264", "ffv1") whose encoders this FFmpeg build has.
std::vector<std::string> available_encoders();

}  // namespace pba
