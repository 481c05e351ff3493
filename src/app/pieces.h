// `pba render-pieces`: a long clip rendered in pieces and joined. After `pba simulate --cache`
// (run first when the cache is missing), each piece is `pba render --from-cache --frames A:B`
// into a lossless FFV1 file, and `pba concat` encodes their frames into the one video
// (video/video_concat.h says why). Here the pieces run a few at a time; with --slurm they are a
// job array after the simulation job, and the concat a job after the array (app/slurm.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace pba {

struct PiecesOptions {
  std::string job;
  std::vector<std::string> sets;  // --set texts, passed on to every step
  std::string cache;              // --cache DIR
  int pieces = 4;
  std::string output;  // -o: .mp4 or .mkv
  std::string work;    // the pieces' folder; "" = OUTPUT.pieces
  int jobs = 0;        // pieces at once here (0 = one per core)
  bool slurm = false;
  int cpus = 0;  // with slurm: CPUs per piece (0 = 2)
  bool quiet = false;
};

// Frames [0, frames) in `pieces` contiguous ranges [A, B), as even as possible. InputError when
// pieces < 1 or more than the frames.
std::vector<std::pair<int, int>> piece_ranges(int frames, int pieces);

// Returns 0 (an error throws).
int run_pieces(const PiecesOptions& options);

}  // namespace pba
