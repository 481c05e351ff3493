// The simulation cache: `pba simulate JOB --cache DIR` (or `pba render ... --cache DIR`) keeps
// what the renderer needs for every output frame, so `pba render --from-cache DIR` and
// `pba figure --from-cache DIR` can try other cameras, lights and sizes without simulating.
//
// DIR holds one file per frame, frame_NNNNN.pbac, each written under a temporary name and
// renamed, and manifest.txt, written last: pba version, the physics keys of the job and their
// CRC-32, the fps, the ground height, and every frame's time, size and CRC-32. Without a
// manifest a cache is incomplete; with another version, another physics or a frame whose
// checksum differs it is refused. Format: docs/cache.md.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "job/job_spec.h"
#include "render/splat_frame.h"

namespace pba {

struct CachedFrame {
  int frame = 0;
  double time = 0;  // simulated s
  SplatFrame splats;
};

// The job keys that decide what a frame holds ("physics"): every key except the camera,
// lights, output and the render keys that only change the look (size, background, ground,
// shadows). A key added to the format counts as physics until it is listed here as a look key.
std::map<std::string, std::string> physics_keys(const JobSpec& job);
// The first physics key (in sorted order) whose value differs between `stored` (named
// `stored_name` in the text, "the cache") and `job`, or that only one sets: "KEY is A in the
// cache, B in JOB"; "" when they agree.
std::string physics_difference(const std::map<std::string, std::string>& stored, const JobSpec& job,
                               const std::string& stored_name);

class CacheWriter {
 public:
  // Creates DIR (InputError when it cannot be written, or holds a cache of another job).
  // `ground_y` is the renderer's ground height when no plane collider faces up.
  CacheWriter(std::string dir, const JobSpec& job, double ground_y);
  void write(const CachedFrame& frame);
  // Writes the manifest: only now is the cache complete.
  void finish();
  std::size_t bytes() const { return bytes_; }

  struct Entry {
    int frame;
    double time;
    std::size_t bytes;
    unsigned long crc;
  };
  // The frames written so far, in order (a checkpoint keeps them: pipeline/checkpoint.h).
  const std::vector<Entry>& entries() const { return entries_; }
  // Resuming: takes the frames an earlier run wrote; InputError unless each file still matches.
  void resume(std::vector<Entry> entries);
  // A frame this writer has written (or resumed), read back and checked.
  CachedFrame reread(int frame) const;

 private:
  std::string dir_;
  std::map<std::string, std::string> keys_;
  int fps_ = 0;
  double ground_y_ = 0;
  std::vector<Entry> entries_;
  std::size_t bytes_ = 0;
};

class CacheReader {
 public:
  // Reads and checks DIR/manifest.txt against `job`: InputError when there is no cache, when it
  // is incomplete, from another pba version, or made from other physics (naming the first key
  // that differs).
  CacheReader(std::string dir, const JobSpec& job);
  // InputError unless the frame is listed and its file matches the manifest (size, CRC-32):
  // checked for every frame before anything is rendered.
  void verify(int frame) const;
  std::vector<int> frames() const;
  double ground_y() const { return ground_y_; }
  // The frame's data; InputError when its file is missing or its checksum differs.
  CachedFrame read(int frame) const;

 private:
  std::string checked_bytes(int frame) const;

  std::string dir_;
  double ground_y_ = 0;
  struct Entry {
    double time;
    std::size_t bytes;
    unsigned long crc;
  };
  std::map<int, Entry> entries_;
};

// "DIR/frame_00042.pbac"
std::string cache_frame_path(const std::string& dir, int frame);

}  // namespace pba
