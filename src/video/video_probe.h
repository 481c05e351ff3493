// Reads videos back with libavformat/libavcodec: metadata for tests and `pba info`, and the
// decoded frames for lossless round-trip tests.
#pragma once

#include <cstddef>  // util/image.h uses size_t without including it
#include <functional>
#include <string>
#include <vector>

#include "util/image.h"

namespace pba {

struct VideoInfo {
  int frames = 0;  // counted by decoding every frame; -1 when not counted
  int width = 0, height = 0;
  double fps = 0;            // the stream's average frame rate
  std::string codec;         // "h264", "ffv1", ...
  std::string pixel_format;  // "yuv420p", "bgr0", ...
  double duration_s = 0;     // of the video stream, else of the container
  std::string color_space;   // "bt709", "gbr" (RGB), "unknown"
};

// InputError naming the file if it cannot be opened or has no video stream. `count_frames`:
// decode every frame to count them (else frames = -1, and only the header is read).
VideoInfo probe_video(const std::string& path, bool count_frames = true);

// Every frame of the first video stream as RGBA8 (alpha 255), in presentation order.
// YUV is converted with the matrix and range the stream is tagged with (BT.601 if untagged).
std::vector<Image> decode_video_frames(const std::string& path);
// The same one frame at a time, without holding them all.
void for_each_video_frame(const std::string& path, const std::function<void(Image&)>& on_frame);

// The VideoSettings::codec names ("h264", "ffv1") whose encoders this FFmpeg build has.
std::vector<std::string> available_encoders();

}  // namespace pba
