#include "render/shader_source.h"

#include <fstream>
#include <sstream>

#include "util/error.h"

namespace pba {

namespace {

std::string read_source(const std::string& dir, const std::string& name) {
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

// Replaces each line `#include "other.glsl"` by that file's source (GLSL has no includes; the
// splat shaders share their buffers, uniforms and footprint code this way).
std::string expand_includes(const std::string& dir, const std::string& name, int depth) {
  if (depth > 8) throw InternalError("shader includes nested too deep at '" + name + "'");
  const std::string source = read_source(dir, name);
  std::string out;
  std::size_t start = 0;
  while (start < source.size()) {
    std::size_t end = source.find('\n', start);
    end = end == std::string::npos ? source.size() : end + 1;
    const std::string line = source.substr(start, end - start);
    const std::string directive = "#include \"";
    if (line.rfind(directive, 0) == 0) {
      const std::size_t close = line.find('"', directive.size());
      if (close == std::string::npos) throw InternalError("bad #include line in '" + name + "'");
      out +=
          expand_includes(dir, line.substr(directive.size(), close - directive.size()), depth + 1);
      if (!out.empty() && out.back() != '\n') out += '\n';
    } else {
      out += line;
    }
    start = end;
  }
  return out;
}

}  // namespace

std::string shader_source(const std::string& dir, const std::string& name) {
  return expand_includes(dir, name, 0);
}

}  // namespace pba
