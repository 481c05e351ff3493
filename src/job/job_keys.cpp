#include "job/job_keys.h"

#include <cmath>
#include <sstream>

#include "job/table_reader.h"

namespace pba {

namespace {

std::string value_text(const toml::node& node) {
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) {
    // 1e7 and 10000000 are the same number to the parser, so they print the same here.
    const double v = f->get();
    if (v == std::floor(v) && std::abs(v) < 9e15) return std::to_string(static_cast<long long>(v));
    return format_number(v);
  }
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = node.as_string()) return "\"" + s->get() + "\"";
  if (const auto* a = node.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + value_text(*a->get(k));
    return out + "]";
  }
  std::ostringstream o;  // dates and times
  node.visit([&](const auto& v) { o << v; });
  return o.str();
}

void flatten(const toml::table& t, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  for (const auto& [key, node] : t) {
    const std::string path = prefix + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, path + ".", out);
    } else if (const auto* a = node.as_array(); a && !a->empty() && a->is_array_of_tables()) {
      for (std::size_t k = 0; k < a->size(); ++k)
        flatten(*a->get(k)->as_table(), path + "[" + std::to_string(k) + "].", out);
    } else {
      out[path] = value_text(node);
    }
  }
}

}  // namespace

std::map<std::string, std::string> flatten_keys(const toml::table& root) {
  std::map<std::string, std::string> out;
  flatten(root, "", out);
  return out;
}

}  // namespace pba
