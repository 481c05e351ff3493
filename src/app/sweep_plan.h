// What `pba sweep --vary` asks for: each --vary is a key and its values, the variants are every
// combination of them (the first --vary varies slowest), each named by its values in a form
// that is safe as a file name: --vary object[0].material.young=1e5,2e5 --vary
// simulation.cfl=0.5 gives "object0.material.young=1e5,simulation.cfl=0.5" and its sibling.
#pragma once

#include <string>
#include <vector>

#include "job/overrides.h"

namespace pba {

struct Vary {
  std::string key;                  // object[0].material.young
  std::vector<std::string> values;  // TOML value texts: "1e5", "[0, 1, 0]"
};

// "key.path=v1,v2,..."; commas inside [...] or "..." belong to a value. InputError naming
// --vary for a missing '=', an empty key or value, or an unbalanced bracket or quote.
Vary parse_vary(const std::string& text);

struct Variant {
  std::string name;                 // the directory name
  std::vector<Override> overrides;  // one per --vary, source "--vary key=value"
};

// The combinations, in order. InputError when a key is varied twice, when two variants get the
// same name, or when there are more than kMaxVariants.
std::vector<Variant> expand_variants(const std::vector<Vary>& varies);
constexpr std::size_t kMaxVariants = 100000;

// "object[0].material.young", "1e5" -> "object0.material.young=1e5": letters, digits and
// ". - + _ =" are kept, [ ] and quotes dropped, any run of other characters becomes one '_'.
std::string name_part(const std::string& key, const std::string& value);

}  // namespace pba
