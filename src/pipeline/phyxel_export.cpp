#include "pipeline/phyxel_export.h"

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sim/continuum.h"
#include "util/error.h"
#include "util/version.h"

namespace pba {

static_assert(std::endian::native == std::endian::little, "PLY writer assumes little endian");

std::string phyxel_frame_path(const std::string& dir, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "phyxels_%05d.ply", frame);
  return (std::filesystem::path(dir) / name).string();
}

void write_phyxel_ply(const std::string& path, const Phyxels& p,
                      const std::vector<Mat3>& gradients) {
  const std::string tmp = path + ".partial";
  const bool heat = !p.temperature.empty();  // temperature only where the job has heat
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path + ": cannot write phyxel export: " + std::strerror(errno));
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
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::remove(tmp.c_str());  // no truncated file is left behind
      throw InternalError(path + ": writing the phyxel export failed: " + reason);
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InternalError(path + ": cannot rename partial export: " + ec.message());
  }
}

}  // namespace pba
