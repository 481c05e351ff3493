#include "pipeline/sim_cache.h"

#include <array>
#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "pipeline/atomic_write.h"
#include "pipeline/file_bytes.h"
#include "pipeline/header_lines.h"
#include "util/byte_reader.h"
#include "util/error.h"
#include "util/output_paths.h"
#include "util/version.h"
#include "video/atomic_file.h"

namespace pba {

static_assert(std::endian::native == std::endian::little, "the cache format is little endian");

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[4] = {'P', 'B', 'A', 'C'};
constexpr std::uint32_t kFormat = 2;
constexpr const char* kManifestHead = "pba-sim-cache 1";

// Look keys: what render --from-cache may change. Prefixes end in '.' or '['.
constexpr std::array<std::string_view, 10> kLookKeys = {
    "camera.",           "light[",        "output.",        "render.width",   "render.height",
    "render.background", "render.ground", "render.shadows", "render.samples", "render.exposure"};

bool is_look_key(const std::string& key) {
  for (std::string_view k : kLookKeys) {
    const bool prefix = k.back() == '.' || k.back() == '[';
    if (prefix ? key.rfind(k, 0) == 0 : key == k) return true;
  }
  return false;
}

std::string manifest_path(const std::string& dir) {
  return (fs::path(dir) / "manifest.txt").string();
}

template <typename T>
void put(std::string& b, const T& v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_vecs(std::string& b, const std::vector<glm::vec3>& v) {
  b.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(glm::vec3));
}

class Input {
 public:
  Input(const std::string& bytes, const std::string& path)
      : in_(bytes, path + ": truncated cache frame") {}
  template <typename T>
  T get() {
    T v;
    in_.take(&v, sizeof v);
    return v;
  }
  template <typename T>
  void get(std::vector<T>& v, std::size_t n) {
    v.resize(n);
    in_.take(v.data(), n * sizeof(T));
  }
  bool done() const { return in_.done(); }

 private:
  ByteReader in_;
};

// Splat colours are few (one per object, a few for colliders): a palette and a 16-bit index
// per splat instead of 12 bytes. More than 65535 colours: stored as they are (palette size 0).
std::string encode(const CachedFrame& f) {
  const SplatFrame& s = f.splats;
  std::vector<glm::vec3> palette;
  std::map<std::array<std::uint32_t, 3>, std::uint16_t> known;  // colour bits -> palette index
  std::vector<std::uint16_t> index(s.colors.size());
  for (std::size_t i = 0; i < s.colors.size() && palette.size() <= 65535; ++i) {
    std::array<std::uint32_t, 3> bits;
    std::memcpy(bits.data(), &s.colors[i], sizeof bits);
    const auto [it, added] = known.emplace(bits, static_cast<std::uint16_t>(palette.size()));
    if (added) palette.push_back(s.colors[i]);
    index[i] = it->second;
  }
  const bool indexed = palette.size() <= 65535;
  std::string b(kMagic, 4);
  put(b, kFormat);
  put(b, static_cast<std::int32_t>(f.frame));
  put(b, f.time);
  put(b, static_cast<std::uint64_t>(s.centers.size()));
  put(b, static_cast<std::uint64_t>(s.sphere_centers.size()));
  put(b, static_cast<std::uint32_t>(indexed ? palette.size() : 0));
  put_vecs(b, s.centers);
  put_vecs(b, s.axis_u);
  put_vecs(b, s.axis_v);
  if (indexed) {
    put_vecs(b, palette);
    b.append(reinterpret_cast<const char*>(index.data()), index.size() * 2);
  } else {
    put_vecs(b, s.colors);
  }
  put_vecs(b, s.sphere_centers);
  put_vecs(b, s.sphere_colors);
  b.append(reinterpret_cast<const char*>(s.sphere_radii.data()), s.sphere_radii.size() * 4);
  // Clip lines of the clipped splats only (sharp edges and thin rims): their indices, then the
  // lines.
  std::vector<std::uint32_t> clipped;
  for (std::size_t i = 0; i < s.clips.size(); ++i)
    if (s.clips[i].a != glm::vec3(0.0f) || s.clips[i].b != glm::vec3(0.0f))
      clipped.push_back(static_cast<std::uint32_t>(i));
  put(b, static_cast<std::uint64_t>(clipped.size()));
  b.append(reinterpret_cast<const char*>(clipped.data()), clipped.size() * 4);
  for (std::uint32_t i : clipped) put(b, s.clips[i]);
  return b;
}

CachedFrame decode(const std::string& bytes, const std::string& path) {
  Input in(bytes, path);
  char magic[4];
  for (char& c : magic) c = in.get<char>();
  if (std::memcmp(magic, kMagic, 4) != 0 || in.get<std::uint32_t>() != kFormat)
    throw InputError(path + ": not a pba cache frame of format " + std::to_string(kFormat));
  CachedFrame f;
  f.frame = in.get<std::int32_t>();
  f.time = in.get<double>();
  const auto n = in.get<std::uint64_t>(), m = in.get<std::uint64_t>();
  const auto colors = in.get<std::uint32_t>();
  if (n > bytes.size() || m > bytes.size()) throw InputError(path + ": truncated cache frame");
  SplatFrame& s = f.splats;
  in.get(s.centers, n);
  in.get(s.axis_u, n);
  in.get(s.axis_v, n);
  if (colors > 0) {
    std::vector<glm::vec3> palette;
    std::vector<std::uint16_t> index;
    in.get(palette, colors);
    in.get(index, n);
    s.colors.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (index[i] >= colors) throw InputError(path + ": bad colour index in cache frame");
      s.colors[i] = palette[index[i]];
    }
  } else {
    in.get(s.colors, n);
  }
  in.get(s.sphere_centers, m);
  in.get(s.sphere_colors, m);
  in.get(s.sphere_radii, m);
  const auto k = in.get<std::uint64_t>();
  if (k > n) throw InputError(path + ": truncated cache frame");
  std::vector<std::uint32_t> clipped;
  std::vector<SplatClip> lines;
  in.get(clipped, k);
  in.get(lines, k);
  if (k > 0) s.clips.resize(n);
  for (std::size_t j = 0; j < k; ++j) {
    if (clipped[j] >= n) throw InputError(path + ": bad clip index in cache frame");
    s.clips[clipped[j]] = lines[j];
  }
  if (!in.done()) throw InputError(path + ": trailing bytes in cache frame");
  return f;
}

}  // namespace

std::map<std::string, std::string> physics_keys(const JobSpec& job) {
  std::map<std::string, std::string> keys;
  for (const auto& [k, v] : job.keys)
    if (!is_look_key(k)) keys[k] = v;
  return keys;
}

std::string physics_difference(const std::map<std::string, std::string>& stored, const JobSpec& job,
                               const std::string& stored_name) {
  const std::map<std::string, std::string> now = physics_keys(job);
  auto a = stored.begin();
  auto b = now.begin();
  while (a != stored.end() || b != now.end()) {
    if (b == now.end() || (a != stored.end() && a->first < b->first))
      return a->first + " is " + a->second + " in " + stored_name + ", not set in " + job.path;
    if (a == stored.end() || b->first < a->first)
      return b->first + " is " + b->second + " in " + job.path + ", not set in " + stored_name;
    if (a->second != b->second)
      return a->first + " is " + a->second + " in " + stored_name + ", " + b->second + " in " +
             job.path;
    ++a, ++b;
  }
  return "";
}

std::string cache_frame_path(const std::string& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.pbac", frame);
  return (fs::path(dir) / name).string();
}

CacheWriter::CacheWriter(std::string dir, const JobSpec& job, double ground_y)
    : dir_(std::move(dir)), keys_(physics_keys(job)), fps_(job.render.fps), ground_y_(ground_y) {
  if (const std::string p = output_dir_problem(dir_); !p.empty())
    throw InputError("--cache " + dir_ + ": cannot write the cache: " + p);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw InputError("--cache " + dir_ + ": cannot create it: " + ec.message());
  // An older manifest would describe frames this run replaces: it goes first, so a run that
  // stops early leaves an incomplete cache, never a complete-looking mix.
  remove_quietly(manifest_path(dir_));
}

void CacheWriter::resume(std::vector<Entry> entries) {
  bytes_ = 0;
  for (const Entry& e : entries) {
    const std::string path = cache_frame_path(dir_, e.frame);
    const std::string bytes = read_file_bytes(path);
    if (bytes.size() != e.bytes || crc32_of(bytes) != e.crc)
      throw InputError(path +
                       ": does not match the checkpoint (changed or damaged); start again "
                       "without --resume");
    bytes_ += e.bytes;
  }
  entries_ = std::move(entries);
}

CachedFrame CacheWriter::reread(int frame) const {
  for (const Entry& e : entries_)
    if (e.frame == frame) {
      const std::string path = cache_frame_path(dir_, frame);
      const std::string bytes = read_file_bytes(path);
      if (bytes.size() != e.bytes || crc32_of(bytes) != e.crc)
        throw InputError(path + ": changed while pba ran");
      return decode(bytes, path);
    }
  throw InputError(dir_ + ": frame " + std::to_string(frame) +
                   " is not in the cache (the run that wrote it had other --frames); start again "
                   "without --resume");
}

void CacheWriter::write(const CachedFrame& f) {
  const std::string bytes = encode(f);
  write_file_atomically(cache_frame_path(dir_, f.frame), bytes, "the cache");
  entries_.push_back({f.frame, f.time, bytes.size(), crc32_of(bytes)});
  bytes_ += bytes.size();
}

void CacheWriter::finish() {
  const std::string keys = key_lines(keys_);
  std::ostringstream m;
  m.precision(17);
  m << kManifestHead << "\nversion " << pba_version() << "\nphysics " << std::hex << crc32_of(keys)
    << std::dec << "\nfps " << fps_ << "\nground_y " << ground_y_ << "\nframes " << entries_.size()
    << "\n"
    << keys;
  for (const Entry& e : entries_)
    m << "frame " << e.frame << " " << e.time << " " << e.bytes << " " << std::hex << e.crc
      << std::dec << "\n";
  write_file_atomically(manifest_path(dir_), m.str(), "the cache manifest");
}

CacheReader::CacheReader(std::string dir, const JobSpec& job) : dir_(std::move(dir)) {
  const std::string where = "--from-cache " + dir_;
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) throw InputError(where + ": no such directory");
  const std::string text = read_file_bytes(manifest_path(dir_));
  if (text.empty()) {
    bool frames = false;
    for (const auto& e : fs::directory_iterator(dir_, ec))
      frames |= e.path().extension() == ".pbac";
    throw InputError(where + (frames ? ": incomplete cache (frames but no manifest.txt: the "
                                       "simulation did not finish); run pba simulate again"
                                     : ": not a pba cache (no manifest.txt)"));
  }
  HeaderLines h(text);
  if (h.line() != kManifestHead) throw InputError(where + ": not a pba cache (manifest.txt)");
  std::map<std::string, std::string> keys;
  std::size_t frames = 0;
  int fps = 0;
  while (h.next()) {
    const std::string& word = h.word();
    if (word == "version") {
      if (const std::string v = h.version_mismatch(); !v.empty())
        throw InputError(where + ": made by " + v + "; simulate again");
    } else if (word == "fps") {
      h.values() >> fps;
    } else if (word == "ground_y") {
      h.values() >> ground_y_;
    } else if (word == "frames") {
      h.values() >> frames;
    } else if (word == "key") {
      if (!h.read_key(keys)) throw InputError(where + ": bad manifest line: " + h.line());
    } else if (word == "frame") {
      int k = 0;
      Entry e{};
      h.values() >> k >> e.time >> e.bytes >> std::hex >> e.crc;
      if (!h.values()) throw InputError(where + ": bad manifest line: " + h.line());
      entries_[k] = e;
    }
  }
  if (entries_.size() != frames || frames == 0)
    throw InputError(where + ": incomplete manifest (" + std::to_string(entries_.size()) + " of " +
                     std::to_string(frames) + " frames listed)");
  if (const std::string d = physics_difference(keys, job, "the cache"); !d.empty())
    throw InputError(where + ": made from other physics: " + d);
  if (fps != job.render.fps)
    throw InputError(where + ": made at " + std::to_string(fps) + " fps, the job has " +
                     std::to_string(job.render.fps));
}

std::vector<int> CacheReader::frames() const {
  std::vector<int> f;
  for (const auto& [k, e] : entries_) f.push_back(k);
  return f;
}

std::string CacheReader::checked_bytes(int frame) const {
  const auto it = entries_.find(frame);
  if (it == entries_.end())
    throw InputError("--from-cache " + dir_ + ": frame " + std::to_string(frame) +
                     " is not in the cache");
  const std::string path = cache_frame_path(dir_, frame);
  std::string bytes = read_file_bytes(path);
  if (bytes.size() != it->second.bytes || crc32_of(bytes) != it->second.crc)
    throw InputError(path +
                     ": does not match the cache's manifest (changed or damaged); "
                     "simulate again");
  return bytes;
}

void CacheReader::verify(int frame) const {
  checked_bytes(frame);
}

CachedFrame CacheReader::read(int frame) const {
  const std::string path = cache_frame_path(dir_, frame);
  CachedFrame f = decode(checked_bytes(frame), path);
  if (f.frame != frame) throw InputError(path + ": holds frame " + std::to_string(f.frame));
  return f;
}

}  // namespace pba
