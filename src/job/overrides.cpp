#include "job/overrides.h"

#include <cctype>

#include "util/error.h"

namespace pba {

namespace {

struct Segment {
  std::string name;
  long index = -1;  // name[index] picks a table of an array of tables
};

[[noreturn]] void fail(const Override& o, const std::string& what) {
  throw InputError(o.source + ": " + what);
}

bool bare_key(const std::string& s) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (!std::isalnum(c) && c != '_' && c != '-') return false;
  return true;
}

std::vector<Segment> split_key(const Override& o) {
  std::vector<Segment> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = o.key.find('.', start);
    std::string part = o.key.substr(start, dot == std::string::npos ? dot : dot - start);
    Segment s;
    if (const std::size_t open = part.find('['); open != std::string::npos) {
      const std::string digits = part.substr(open + 1, part.size() - open - 2);
      if (part.back() != ']' || digits.empty() || digits.size() > 6 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        fail(o, "expected a key path like object[1].material.young, got '" + o.key + "'");
      s.index = std::stol(digits);
      part.resize(open);
    }
    if (!bare_key(part))
      fail(o, "expected a key path like object[1].material.young, got '" + o.key + "'");
    s.name = part;
    out.push_back(s);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (out.back().index >= 0) fail(o, "the last part of '" + o.key + "' must be a key, not [n]");
  return out;
}

// The value as TOML ("640", "[1, 2, 3]", "\"a b\""), or as a string when it is not TOML (so
// `-o out.mp4` and `--set output.video=out.mp4` need no quotes). The parsed node remembers
// `o.source` as its file, which loc_of reports instead of the job file.
toml::table parse_value(const Override& o) {
  try {
    toml::table t = toml::parse("v = " + o.value, o.source);
    if (t.size() == 1 && t.get("v")) return t;
  } catch (const toml::parse_error&) {
  }
  std::string quoted = "\"";
  for (char c : o.value) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (static_cast<unsigned char>(c) < 0x20) fail(o, "control characters are not allowed");
    quoted += c;
  }
  quoted += '"';
  try {
    return toml::parse("v = " + quoted, o.source);
  } catch (const toml::parse_error& e) {
    fail(o, "expected a TOML value, got '" + o.value + "': " + std::string(e.description()));
  }
}

}  // namespace

Override parse_set_option(const std::string& text) {
  const std::size_t eq = text.find('=');
  Override o{text.substr(0, eq), eq == std::string::npos ? "" : text.substr(eq + 1),
             "--set " + text};
  if (eq == std::string::npos || eq == 0)
    fail(o, "expected key.path=value, e.g. --set render.width=640");
  return o;
}

void apply_overrides(toml::table& root, const std::vector<Override>& overrides) {
  for (const Override& o : overrides) {
    const std::vector<Segment> path = split_key(o);
    toml::table* t = &root;
    std::string at;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Segment& s = path[i];
      at += (at.empty() ? "" : ".") + s.name;
      toml::node* node = t->get(s.name);
      if (s.index >= 0) {
        toml::array* a = node ? node->as_array() : nullptr;
        const std::size_t n = a && a->is_array_of_tables() ? a->size() : 0;
        if (static_cast<std::size_t>(s.index) >= n)
          fail(o, at + "[" + std::to_string(s.index) + "]: the job has " + std::to_string(n) +
                      " [[" + s.name + "]] table" + (n == 1 ? "" : "s"));
        t = a->get(static_cast<std::size_t>(s.index))->as_table();
        at += "[" + std::to_string(s.index) + "]";
        continue;
      }
      if (!node) node = t->insert(s.name, toml::table{}).first->second.as_table();
      if (!node->is_table()) fail(o, at + " is not a table in the job");
      t = node->as_table();
    }
    if (o.erase) {
      t->erase(path.back().name);
      continue;
    }
    toml::table value = parse_value(o);
    // The key remembers the option too, for "unknown key" messages.
    const toml::key key(path.back().name, value.get("v")->source());
    value.get("v")->visit([&](auto& v) { t->insert_or_assign(key, std::move(v)); });
  }
}

}  // namespace pba
