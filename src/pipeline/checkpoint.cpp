#include "pipeline/checkpoint.h"

#include <bit>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "pipeline/atomic_write.h"
#include "pipeline/file_bytes.h"
#include "pipeline/header_lines.h"
#include "sim/state_archive.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/version.h"
#include "video/atomic_file.h"

namespace pba {

static_assert(std::endian::native == std::endian::little, "checkpoints are little endian");

namespace {

// The number counts the layouts of the state that follows: 2 since the reference update keeps
// each row's drift (an incremental rebase), 3 since the neighbourhoods hold the hourglass
// term's row weight and rest sums, 5 since they hold the second-order rows' d_ij.
constexpr const char* kFormat = "pba-checkpoint ";
constexpr const char* kHead = "pba-checkpoint 5";

}  // namespace

std::string checkpoint_path(const std::string& dir) {
  return (std::filesystem::path(dir) / "checkpoint.pbak").string();
}

Checkpointer::Checkpointer(std::string dir, const JobSpec& job, int every)
    : dir_(std::move(dir)), job_(&job), every_(every) {}

void Checkpointer::save(int k, const Simulator& sim, const Watchdog& watchdog,
                        const FrameBuilder& builder, const CacheWriter& cache) {
  StateWriter state;
  state(sim, watchdog, builder);
  std::ostringstream h;
  h.precision(17);
  h << kHead << "\nversion " << pba_version() << "\nframe " << k << "\nstate "
    << state.bytes().size() << " " << std::hex << crc32_of(state.bytes()) << std::dec << "\n";
  h << key_lines(physics_keys(*job_));
  for (const CacheWriter::Entry& e : cache.entries())
    h << "cached " << e.frame << " " << e.time << " " << e.bytes << " " << std::hex << e.crc
      << std::dec << "\n";
  h << "end\n";
  write_file_atomically(checkpoint_path(dir_), h.str() + state.bytes(), "the checkpoint");
  saved_ = k;
}

void Checkpointer::frame_done(int k, const Simulator& sim, const Watchdog& watchdog,
                              const FrameBuilder& builder, const CacheWriter& cache) {
  if (saved_ == k) return;
  if (interrupt_signal() != 0 || (every_ > 0 && (k + 1) % every_ == 0))
    save(k, sim, watchdog, builder, cache);
}

void Checkpointer::finish() {
  remove_quietly(checkpoint_path(dir_));
}

int Checkpointer::resume(Simulator& sim, Watchdog& watchdog, FrameBuilder& builder,
                         CacheWriter& cache, bool quiet) {
  const std::string path = checkpoint_path(dir_);
  remove_stale_temporaries(dir_);  // of a run that was killed while it wrote
  const std::string file = read_file_bytes(path);
  if (file.empty()) {
    if (!quiet)
      std::fprintf(stderr, "pba: --resume: no checkpoint in %s; starting at frame 0\n",
                   dir_.c_str());
    return 0;
  }
  const std::string again = "; start again without --resume (or with another --cache)";
  const std::size_t end = file.find("\nend\n");
  if (file.rfind(kFormat, 0) == 0 && file.rfind(std::string(kHead) + "\n", 0) != 0)
    throw InputError(path + ": a checkpoint in another format (" + file.substr(0, file.find('\n')) +
                     ", this pba reads " + kHead + ")" + again);
  if (file.rfind(std::string(kHead) + "\n", 0) != 0 || end == std::string::npos)
    throw InputError(path + ": not a pba checkpoint" + again);
  HeaderLines h(file.substr(0, end));
  int frame = -1;
  std::size_t bytes = 0;
  unsigned long crc = 0;
  std::map<std::string, std::string> keys;
  std::vector<CacheWriter::Entry> entries;
  while (h.next()) {
    const std::string& word = h.word();
    if (word == "version") {
      if (const std::string v = h.version_mismatch(); !v.empty())
        throw InputError(path + ": written by " + v + again);
    } else if (word == "frame") {
      h.values() >> frame;
    } else if (word == "state") {
      h.values() >> bytes >> std::hex >> crc;
    } else if (word == "key") {
      if (!h.read_key(keys)) throw InputError(path + ": bad line: " + h.line() + again);
    } else if (word == "cached") {
      CacheWriter::Entry e{};
      h.values() >> e.frame >> e.time >> e.bytes >> std::hex >> e.crc;
      entries.push_back(e);
    }
    if (!h.values()) throw InputError(path + ": bad line: " + h.line() + again);
  }
  if (const std::string d = physics_difference(keys, *job_, "the checkpoint"); !d.empty())
    throw InputError(path + ": a checkpoint of another job: " + d + again);
  const std::string_view state = std::string_view(file).substr(end + 5);
  if (frame < 0 || frame >= job_->frame_count() || state.size() != bytes || crc32_of(state) != crc)
    throw InputError(path + ": damaged checkpoint (frame or state does not match its header)" +
                     again);
  const std::string state_bytes(state);
  StateReader reader(state_bytes, path);
  reader(sim, watchdog, builder);
  if (!reader.done())
    throw InputError(path + ": damaged checkpoint (state longer than this simulator's)" + again);
  cache.resume(std::move(entries));
  saved_ = frame;
  if (!quiet)
    std::fprintf(stderr, "pba: resuming after frame %d of %d (%s)\n", frame, job_->frame_count(),
                 path.c_str());
  return frame + 1;
}

}  // namespace pba
