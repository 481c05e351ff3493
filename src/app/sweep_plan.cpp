#include "app/sweep_plan.h"

#include <cctype>
#include <map>
#include <set>

#include "util/error.h"

namespace pba {

namespace {

[[noreturn]] void fail(const std::string& text, const std::string& what) {
  throw InputError("--vary " + text + ": " + what +
                   " (expected key.path=v1,v2,..., e.g. --vary object[0].material.young=1e5,2e5)");
}

// Names longer than this are cut and end in a hash of the whole name, so they stay unique and
// well under the 255 bytes a file name may have.
constexpr std::size_t kMaxName = 160;

std::string hash_hex(const std::string& s) {
  unsigned long long h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (int i = 0; i < 16; ++i, h >>= 4) out += digits[h & 15];
  return out;
}

}  // namespace

Vary parse_vary(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) fail(text, "no '='");
  Vary v{text.substr(0, eq), {}};
  if (v.key.empty()) fail(text, "no key before '='");
  std::string cur;
  int depth = 0;
  bool quoted = false;
  auto push = [&] {
    if (cur.empty()) fail(text, "an empty value");
    v.values.push_back(cur);
    cur.clear();
  };
  for (std::size_t i = eq + 1; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') quoted = !quoted;
    if (!quoted && c == '[') ++depth;
    if (!quoted && c == ']' && --depth < 0) fail(text, "a ']' without '['");
    if (c == ',' && depth == 0 && !quoted) {
      push();
      continue;
    }
    cur += c;
  }
  if (quoted) fail(text, "an unclosed '\"'");
  if (depth != 0) fail(text, "an unclosed '['");
  push();
  return v;
}

std::string name_part(const std::string& key, const std::string& value) {
  std::string out;
  for (char c : key + "=" + value) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '[' || c == ']' || c == '"' || c == '\'') continue;
    if (std::isalnum(u) || c == '.' || c == '-' || c == '+' || c == '_' || c == '=')
      out += c;
    else if (out.empty() || out.back() != '_')  // "0, 1" -> "0_1"
      out += '_';
  }
  return out;
}

std::vector<Variant> expand_variants(const std::vector<Vary>& varies) {
  std::set<std::string> keys;
  std::size_t count = 1;
  for (const Vary& v : varies) {
    if (!keys.insert(v.key).second)
      throw InputError("--vary " + v.key + ": the key is varied twice (give one --vary per key)");
    count *= v.values.size();
    if (count > kMaxVariants)
      throw InputError("--vary: more than " + std::to_string(kMaxVariants) + " variants");
  }
  if (varies.empty()) throw InputError("sweep: give at least one --vary key.path=v1,v2,...");
  std::vector<Variant> out(count);
  std::size_t stride = count;
  for (const Vary& v : varies) {
    stride /= v.values.size();
    for (std::size_t i = 0; i < count; ++i) {
      const std::string& value = v.values[(i / stride) % v.values.size()];
      Variant& x = out[i];
      x.name += (x.name.empty() ? "" : ",") + name_part(v.key, value);
      x.overrides.push_back({v.key, value, "--vary " + v.key + "=" + value});
    }
  }
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::string& name = out[i].name;
    if (name.size() > kMaxName) name = name.substr(0, kMaxName - 17) + "-" + hash_hex(name);
    if (name.empty() || name[0] == '.' || name[0] == '-') name = "v" + name;
    const auto [it, fresh] = seen.emplace(name, i);
    if (!fresh)
      throw InputError("--vary: two variants have the same name '" + name +
                       "' (values that differ only in characters a file name cannot hold)");
  }
  return out;
}

}  // namespace pba
