#include "render/shader_source.h"

#include <fstream>
#include <sstream>

#include "util/error.h"

namespace pba {

std::string shader_source(const std::string& dir, const std::string& name) {
  if (!dir.empty()) {
    const std::string path = dir + "/" + name;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("cannot read shader file '" + path + "'");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  for (std::size_t i = 0; i < kEmbeddedShaderCount; ++i)
    if (name == kEmbeddedShaders[i].name) return kEmbeddedShaders[i].source;
  throw InternalError("no embedded shader named '" + name + "'");
}

}  // namespace pba
