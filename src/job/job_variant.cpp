#include "job/job_variant.h"

#include <filesystem>
#include <sstream>

#include "job/job_parser.h"
#include "job/toml_prescan.h"
#include "util/error.h"

namespace pba {

namespace fs = std::filesystem;

std::string variant_job_text(const std::string& path, const std::vector<Override>& overrides) {
  const std::string text = read_job_text(path);
  prescan_toml(text, path);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(FileLoc{path}, "TOML syntax error: " + std::string(e.description()));
  }
  apply_overrides(root, overrides);
  const fs::path dir = fs::absolute(fs::path(path).parent_path());
  if (toml::array* objects = root["object"].as_array())
    for (toml::node& o : *objects)
      if (toml::table* t = o.as_table())
        if (toml::value<std::string>* mesh = (*t)["mesh"].as_string())
          if (fs::path(mesh->get()).is_relative())
            *mesh = (dir / mesh->get()).lexically_normal().string();
  std::ostringstream out;
  out << "# written by pba sweep from " << path << "\n" << toml::toml_formatter(root) << "\n";
  return out.str();
}

}  // namespace pba
