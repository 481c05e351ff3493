// `pba concat`: joins the pieces of a clip rendered in parts (`pba render --from-cache --frames
// A:B`, one Slurm array task each) into one video whose decoded frames are those of a render
// of the whole clip in one go.
//
// The pieces are lossless (FFV1 in Matroska) and the join is one final encode of their decoded
// frames with the same encoder and settings a direct render uses, not a copy of H.264 packets:
// x264 carries rate control, lookahead and reference frames across the whole clip, so pieces
// encoded apart (even with a closed GOP at each boundary) decode to other frames than a clip
// encoded in one go; a final encode of the exact frames gives the identical stream.
#pragma once

#include <string>
#include <vector>

namespace pba {

struct ConcatSettings {
  std::string output;  // .mp4 (H.264) or .mkv (FFV1)
  int crf = 18;        // H.264 only, as [output] crf
  std::string preset = "medium";
};

// Decodes every piece in order and encodes its frames into settings.output (written under a
// temporary name and renamed). InputError naming the piece when one cannot be read or differs
// from the first in size or frame rate, or when no piece is given. Returns the frames written.
int concat_videos(const std::vector<std::string>& pieces, const ConcatSettings& settings);

}  // namespace pba
