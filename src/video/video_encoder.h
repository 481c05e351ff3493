// Encodes RGBA frames to a video file: H.264 (libx264, yuv420p, BT.709, MP4 + faststart) for
// distribution, or FFV1 (lossless, bgr0, MKV) for exact archives. The file appears under its
// final path only after finish(); see atomic_file.h. Use from one thread only.
#pragma once

#include <cstddef>  // util/image.h uses size_t without including it
#include <memory>
#include <string>

#include "util/image.h"

namespace pba {

constexpr int kEncoderThreads = 4;

struct VideoSettings {
  std::string path;  // .mp4 for h264, .mkv for ffv1
  int width = 0, height = 0, fps = 30;
  std::string codec = "h264";     // h264 | ffv1
  int crf = 18;                   // h264 only: 0..51, lower is better
  std::string preset = "medium";  // h264 only: an x264 preset name
  // Encoder threads. x264's output depends on its thread count, so a fixed count (not one per
  // core) makes the same frames encode to the same bytes on any machine: a clip rendered in
  // pieces on a cluster and joined (video/video_concat.h) equals a render in one go. 0 = auto.
  int threads = kEncoderThreads;
};

// Checks codec, size, fps, crf, preset and extension (InputError), but not the directory:
// lets a caller reject bad settings before it creates any output directory.
void validate_video_settings(const VideoSettings& settings);

class VideoEncoder {
 public:
  // Validates the settings (InputError) and opens the output under temporary_path().
  // InternalError with FFmpeg's message if the library fails.
  explicit VideoEncoder(const VideoSettings& settings);
  ~VideoEncoder();  // not finished: closes and deletes the temporary file
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;
  VideoEncoder(VideoEncoder&&) noexcept;
  VideoEncoder& operator=(VideoEncoder&&) noexcept;

  // Appends one frame (alpha is ignored). InputError if its size differs from the settings.
  void write(const Image& frame);
  // Flushes the encoder, writes the trailer and renames the temporary file to settings.path.
  void finish();

  const std::string& temporary_path() const;
  int frames_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pba
