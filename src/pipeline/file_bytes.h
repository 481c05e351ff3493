// A whole file as bytes, and the CRC-32 (zlib) the cache and the checkpoints check them with.
#pragma once

#include <string>
#include <string_view>

namespace pba {

// The file's bytes; "" when it cannot be read.
std::string read_file_bytes(const std::string& path);

unsigned long crc32_of(std::string_view bytes);

}  // namespace pba
