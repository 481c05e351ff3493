#include "util/text.h"

#include <cstdio>

namespace pba {

std::string shorten(std::string_view text, std::size_t max) {
  std::string out;
  std::size_t shown = 0, i = 0;
  for (; i < text.size() && shown < max; ++i, ++shown) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04X", c);
      out += esc;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (i < text.size()) {
    // Drop a UTF-8 sequence the cut left incomplete.
    std::size_t k = out.size();
    int continuation = 0;
    while (k > 0 && (static_cast<unsigned char>(out[k - 1]) & 0xC0) == 0x80) --k, ++continuation;
    if (k > 0 && static_cast<unsigned char>(out[k - 1]) >= 0xC0) {
      const unsigned lead = static_cast<unsigned char>(out[k - 1]);
      if (continuation < (lead >= 0xF0 ? 3 : lead >= 0xE0 ? 2 : 1)) out.resize(k - 1);
    }
    out += "... (" + std::to_string(text.size()) + " bytes)";
  }
  return out;
}

std::string format_limit(double limit) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", limit);
  return s;
}

}  // namespace pba
