// Text taken from input files, made fit for an error message: control characters are escaped
// (a NUL as \u0000, so it cannot cut the message short) and anything longer than `max`
// characters is cut with an ellipsis that says how long it was (a 4 MB value is not echoed).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace pba {

constexpr std::size_t kMaxShownChars = 64;

std::string shorten(std::string_view text, std::size_t max = kMaxShownChars);

// A limit for a message, in the shortest form ("1e+09", "1024").
std::string format_limit(double limit);

}  // namespace pba
