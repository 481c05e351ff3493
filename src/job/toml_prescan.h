// A pass over job text before toml++ sees it. toml++ 3.3.0 (Debian 12) reaches
// TOML_UNREACHABLE (undefined behaviour) when it tests a code point in U+00A1..U+0499 for
// whitespace: anywhere outside a string or comment, and after a line-ending backslash in a
// multi-line string (upstream marzer/tomlplusplus#190 and #295; found by tests/fuzz/fuzz_job).
// No non-ASCII character is valid TOML outside strings and comments, so those are reported
// here as an InputError at FILE:LINE:COLUMN, as is one right after a line-ending backslash.
#pragma once

#include <string>
#include <string_view>

namespace pba {

void prescan_toml(std::string_view text, const std::string& path);

}  // namespace pba
