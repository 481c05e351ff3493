// Checkpoints for --resume. A run with --cache DIR keeps DIR/checkpoint.pbak: at the end of an
// output frame, the whole evolving state of the simulator, the watchdog and the frame builder
// (sim/state_archive.h) and the list of cache frames written so far. It is written every `every`
// frames and when the run is interrupted (SIGINT / SIGTERM: the frame under way is finished first),
// each time under a temporary name and renamed, and removed when the cache is complete. A run with
// --resume reads it into a simulator built from the same job and goes on from the next frame:
// the cache (and a render's frames) are byte-identical to an uninterrupted run's.
//
// Format: text lines (pba-checkpoint 4, version, frame, state bytes and CRC-32, the physics keys,
// one line per cache frame), "end", then the state bytes. A checkpoint of another pba version or
// of other physics (the job's keys after --set, except the look keys of pipeline/sim_cache.h) is
// refused, naming the first key that differs.
#pragma once

#include <string>

#include "job/job_spec.h"
#include "pipeline/frame_builder.h"
#include "pipeline/sim_cache.h"
#include "sim/simulator.h"
#include "sim/watchdog.h"

namespace pba {

constexpr int kDefaultCheckpointEvery = 10;  // frames

// "DIR/checkpoint.pbak"
std::string checkpoint_path(const std::string& dir);

class Checkpointer {
 public:
  // `every` frames between checkpoints (0 = only when interrupted).
  Checkpointer(std::string dir, const JobSpec& job, int every);
  // Reads DIR's checkpoint into `sim`, `watchdog`, `builder` (built from the job as for a new
  // run) and `cache`; returns the first frame still to simulate (0 without a checkpoint, with a
  // note on stderr unless quiet). InputError for a checkpoint of another job or version, or a
  // damaged one.
  int resume(Simulator& sim, Watchdog& watchdog, FrameBuilder& builder, CacheWriter& cache,
             bool quiet);
  // After frame `k` is complete and cached: writes a checkpoint every `every` frames, and
  // always once a signal has arrived (the caller then stops).
  void frame_done(int k, const Simulator& sim, const Watchdog& watchdog,
                  const FrameBuilder& builder, const CacheWriter& cache);
  // The cache is complete: the checkpoint goes.
  void finish();
  int saved() const { return saved_; }  // frame of the last checkpoint written or read, or -1

 private:
  void save(int k, const Simulator& sim, const Watchdog& watchdog, const FrameBuilder& builder,
            const CacheWriter& cache);

  std::string dir_;
  const JobSpec* job_;
  int every_;
  int saved_ = -1;  // the frame of the last checkpoint written
};

}  // namespace pba
