#include "pipeline/phyxel_export.h"

#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sim/continuum.h"
#include "util/error.h"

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
    if (!out) throw InputError(path + ": cannot write phyxel export");
    out << "ply\nformat binary_little_endian 1.0\ncomment pba phyxels\nelement vertex " << p.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n"
           "property float vx\nproperty float vy\nproperty float vz\n"
           "property float detJ\nproperty float strain\nproperty uchar body\n"
        << (heat ? "property float temperature\nproperty float liquid_fraction\n" : "")
        << "end_header\n";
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
      if (heat) {
        put(static_cast<float>(p.temperature[i]));
        put(static_cast<float>(p.liquid_fraction.empty() ? 0.0 : p.liquid_fraction[i]));
      }
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (!out) throw InternalError(path + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InternalError(path + ": cannot rename partial export: " + ec.message());
}

}  // namespace pba
