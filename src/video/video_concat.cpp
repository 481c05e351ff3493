#include "video/video_concat.h"

#include <cmath>
#include <optional>

#include "util/error.h"
#include "util/interrupt.h"
#include "video/video_encoder.h"
#include "video/video_probe.h"

namespace pba {

int concat_videos(const std::vector<std::string>& pieces, const ConcatSettings& s) {
  if (pieces.empty()) throw InputError("concat: no pieces given");
  const VideoInfo first = probe_video(pieces[0], false);
  const int fps = static_cast<int>(std::lround(first.fps));
  if (fps <= 0 || std::abs(first.fps - fps) > 1e-6)
    throw InputError(pieces[0] + ": frame rate " + std::to_string(first.fps) +
                     " is not a whole number of frames per second");
  VideoSettings vs;
  vs.path = s.output;
  vs.width = first.width;
  vs.height = first.height;
  vs.fps = fps;
  const std::string ext = s.output.size() >= 4 ? s.output.substr(s.output.size() - 4) : "";
  vs.codec = ext == ".mkv" ? "ffv1" : "h264";
  vs.crf = s.crf;
  vs.preset = s.preset;
  for (const std::string& p : pieces) {
    const VideoInfo i = probe_video(p, false);
    if (i.width != first.width || i.height != first.height || std::abs(i.fps - first.fps) > 1e-6)
      throw InputError(p + ": " + std::to_string(i.width) + "x" + std::to_string(i.height) +
                       " at " + std::to_string(i.fps) + " fps, but " + pieces[0] + " is " +
                       std::to_string(first.width) + "x" + std::to_string(first.height) + " at " +
                       std::to_string(first.fps) + " fps");
  }
  VideoEncoder encoder(vs);
  for (const std::string& p : pieces)
    for_each_video_frame(p, [&](Image& img) {
      throw_if_interrupted();
      encoder.write(img);
    });
  encoder.finish();
  return encoder.frames_written();
}

}  // namespace pba
