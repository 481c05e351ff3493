#include "pipeline/phyxel_export.h"

#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sim/continuum.h"
#include "util/error.h"
#include "util/version.h"
#include "video/atomic_file.h"

namespace pba {

static_assert(std::endian::native == std::endian::little, "PLY writer assumes little endian");

std::string phyxel_frame_path(const std::string& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "phyxels_%05d.ply", frame);
  return (std::filesystem::path(dir) / name).string();
}

void write_phyxel_ply(const std::string& path, const Phyxels& p,
                      const std::vector<Mat3>& gradients) {
  // Per process (PID), so two exports into one folder never write the same temporary file.
  TemporaryFile tmp(path);
  const bool heat = !p.temperature.empty();  // temperature only where the job has heat
  {
    std::ofstream out(tmp.path(), std::ios::binary);
    if (!out) throw_cannot_create(path + ": cannot write phyxel export", errno);
    out << "ply\nformat binary_little_endian 1.0\ncomment pba " << pba_version()
        << " phyxels\nelement vertex " << p.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n"
           "property float vx\nproperty float vy\nproperty float vz\n"
           "property float detJ\nproperty float strain\nproperty uchar body\n";
    const bool plastic = !p.plastic_strain.empty();
    if (plastic) out << "property float plastic\n";
    if (heat) out << "property float temperature\nproperty float liquid_fraction\n";
    out << "end_header\n";
    std::vector<char> buf;
    buf.reserve(p.size() * 33);
    auto put = [&](float v) {
      const char* b = reinterpret_cast<const char*>(&v);
      buf.insert(buf.end(), b, b + 4);
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int c = 0; c < 3; ++c) put(static_cast<float>(p.position[i][c]));
      for (int c = 0; c < 3; ++c) put(static_cast<float>(p.velocity[i][c]));
      put(static_cast<float>(gradients[i].determinant()));
      put(static_cast<float>(green_strain(gradients[i]).norm()));
      buf.push_back(static_cast<char>(p.body[i] & 0xff));
      if (plastic) put(static_cast<float>(p.plastic_strain[i].norm()));
      if (heat) {
        put(static_cast<float>(p.temperature[i]));
        put(static_cast<float>(p.liquid_fraction.empty() ? 0.0 : p.liquid_fraction[i]));
      }
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    out.close();  // a full disk often shows only when the buffer is flushed
    if (!out)     // ~TemporaryFile removes the truncated file
      throw InternalError(path + ": writing the phyxel export failed: " + std::strerror(errno));
  }
  tmp.commit();
}

namespace {
// N for "phyxels_N.ply" (N of 5 digits or more), else -1.
long exported_frame(const std::string& name) {
  const std::string prefix = "phyxels_", suffix = ".ply";
  if (name.size() < prefix.size() + 5 + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return -1;
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(digits);
}
}  // namespace

std::string phyxel_manifest_path(const std::string& dir) {
  return (std::filesystem::path(dir) / "phyxels.json").string();
}

void begin_phyxel_export(const std::string& dir) {
  const std::string manifest = phyxel_manifest_path(dir);
  if (::unlink(manifest.c_str()) != 0 && errno != ENOENT)
    throw InternalError(manifest +
                        ": cannot remove the previous manifest: " + std::strerror(errno));
}

void finish_phyxel_export(const std::string& dir, int frames, int fps, std::size_t phyxels,
                          const std::string& job_path) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (exported_frame(entry.path().filename().string()) >= frames)
      std::filesystem::remove(entry.path(), ec);
  const std::string manifest = phyxel_manifest_path(dir);
  TemporaryFile tmp(manifest);
  std::ofstream out(tmp.path());
  if (!out) throw_cannot_create(manifest + ": cannot write the export manifest", errno);
  std::string quoted;  // a JSON string: escape what must be
  for (const char c : job_path) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", c);
      quoted += esc;
    } else {
      quoted += c;
    }
  }
  out << "{\n  \"files\": \"phyxels_%05d.ply\",\n  \"frames\": " << frames
      << ",\n  \"fps\": " << fps << ",\n  \"phyxels\": " << phyxels << ",\n  \"job\": \"" << quoted
      << "\"\n}\n";
  out.close();
  if (!out)
    throw InternalError(manifest + ": writing the manifest failed: " + std::strerror(errno));
  tmp.commit();
}

}  // namespace pba
