#include "pipeline/atomic_write.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "util/error.h"
#include "video/atomic_file.h"

namespace pba {

void write_file_atomically(const std::string& path, const std::string& bytes,
                           const std::string& what) {
  const std::string tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path + ": cannot write " + what + ": " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();  // a full disk often shows only when the buffer is flushed
    if (!out) {
      const std::string reason = std::strerror(errno);
      remove_quietly(tmp);
      throw InternalError(path + ": writing " + what + " failed: " + reason);
    }
  }
  commit_temporary(tmp, path);
}

}  // namespace pba
