#include "pipeline/run_stats.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "util/error.h"
#include "util/version.h"
#include "video/atomic_file.h"

namespace pba {

double RunStats::overlap_ratio() const {
  double sum = 0;
  for (const auto& [name, s] : pipeline) sum += s;
  return sum > 0 ? wall_seconds / sum : 0.0;
}

std::string RunStats::to_json() const {
  std::ostringstream o;
  o.precision(9);
  auto object = [&](const std::map<std::string, double>& m) {
    o << "{";
    bool first = true;
    for (const auto& [k, v] : m) {
      o << (first ? "" : ", ") << '"' << k << "\": " << v;
      first = false;
    }
    o << "}";
  };
  o << "{\n  \"version\": \"" << pba_version() << "\",\n  \"phyxels\": " << phyxels
    << ",\n  \"surfels\": " << surfels << ",\n  \"neighbors_mean\": " << neighbors_mean
    << ",\n  \"frames\": " << frames << ",\n  \"time_step\": " << time_step
    << ",\n  \"substeps\": " << substeps
    << (rebases >= 0 ? ",\n  \"rebases\": " + std::to_string(rebases) : std::string())
    << (cache_bytes ? ",\n  \"cache_bytes\": " + std::to_string(cache_bytes) : std::string())
    << ",\n  \"phyxel_steps\": " << phyxel_steps() << ",\n  \"wall_seconds\": " << wall_seconds
    << ",\n  \"phyxel_steps_per_second\": "
    << (wall_seconds > 0 ? phyxel_steps() / wall_seconds : 0.0) << ",\n  \"stages\": ";
  object(stages);
  o << ",\n  \"pipeline\": ";
  object(pipeline);
  o << ",\n  \"overlap_ratio\": " << overlap_ratio() << "\n}\n";
  return o.str();
}

void write_stats(const std::string& path, const RunStats& stats) {
  TemporaryFile tmp(path);
  std::ofstream out(tmp.path());
  if (!out) throw_cannot_create(path + ": cannot write stats file", errno);
  out << stats.to_json();
  out.close();  // a full disk often shows only when the buffer is flushed
  if (!out) throw InternalError(path + ": writing the stats file failed: " + std::strerror(errno));
  tmp.commit();
}

}  // namespace pba
