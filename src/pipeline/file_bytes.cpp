#include "pipeline/file_bytes.h"

#include <zlib.h>

#include <fstream>
#include <sstream>

namespace pba {

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

unsigned long crc32_of(std::string_view bytes) {
  return crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()));
}

}  // namespace pba
