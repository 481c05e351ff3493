#include "job/toml_prescan.h"

#include <cstdio>

#include "util/error.h"

namespace pba {

namespace {

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& path) : t_(text), path_(path) {
    if (starts("\xEF\xBB\xBF")) i_ = 3;  // a UTF-8 byte order mark (toml++ skips it)
  }

  // A quote opens a string only where TOML allows one (toml++ reads ahead over a quote that
  // follows a bare value, "0.0\"\"\"x", so treating every quote as a string would be wrong):
  // at the start of a key (line start, after '{', after ',' in an inline table, after '.' in
  // a key, in a table header) or of a value (after '=', '[' or ',' in an array).
  // A bare value (a number, date or boolean) runs to a value terminator (whitespace, ',', ']',
  // '}', '#'): toml++ reads on over anything else, '[' '{' '=' and quotes included
  // ("a = [-[[[\"..."), so none of those opens an array, table or string inside it.
  void run() {
    bool key = true;      // in a key: a '.' may be followed by a quoted part
    bool bare = false;    // in a bare value
    char prev = '\n';     // last significant character outside strings and comments
    std::string nesting;  // 'h' table header, 'a' array, '{' inline table
    while (i_ < t_.size()) {
      const char c = t_[i_];
      const bool string_may_start = !bare && (prev == '\n' || prev == '=' || prev == '[' ||
                                              prev == '{' || prev == ',' || (prev == '.' && key));
      if (c == '#') {
        while (i_ < t_.size() && t_[i_] != '\n') advance();
        continue;
      }
      if ((c == '"' || c == '\'') && string_may_start) {
        if (starts(c == '"' ? "\"\"\"" : "\'\'\'"))
          skip(3), multi_line(c);
        else
          advance(), single_line(c);
        prev = '"';
        continue;
      }
      if (static_cast<unsigned char>(c) >= 0x80)
        fail("a non-ASCII character " + code_point() + " outside a string or comment");
      const bool terminator =
          c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',' || c == ']' || c == '}';
      if (bare && !terminator) {
        prev = 'x';  // part of the bare value
        advance();
        continue;
      }
      bare = !key && !terminator && c != '[' && c != '{' && c != '=' && c != '"' && c != '\'';
      if (c == '\n' && nesting.empty()) {
        key = true, prev = '\n';
      } else if (c == '=') {
        // Only the separator after a key may be followed by a string: a second '=' is part
        // of a bare value ("a = 1.=\"..."), which toml++ reads on over.
        prev = key ? c : 'x', key = false;
      } else if (c == '{') {
        nesting += '{', key = true, prev = c;
      } else if (c == '[') {
        nesting += key ? 'h' : 'a', prev = c;
      } else if (c == ',') {
        key = !nesting.empty() && nesting.back() == '{', prev = c;
      } else if (c == ']' || c == '}') {
        if (!nesting.empty()) nesting.pop_back();
        key = false, prev = c;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
        prev = c;
      }
      advance();
    }
  }

 private:
  bool starts(std::string_view s) const { return t_.substr(i_, s.size()) == s; }
  void advance() {
    if (t_[i_] == '\n') {
      ++line_, column_ = 1;
    } else if ((static_cast<unsigned char>(t_[i_]) & 0xC0) != 0x80) {
      ++column_;  // columns count code points, not continuation bytes
    }
    ++i_;
  }
  void skip(int n) {
    for (int k = 0; k < n && i_ < t_.size(); ++k) advance();
  }

  // "U+00E9" for the UTF-8 sequence at i_ (or "byte 0xE9" when it is malformed).
  std::string code_point() const {
    const auto b = [&](std::size_t k) {
      return k < t_.size() ? static_cast<unsigned char>(t_[k]) : 0u;
    };
    const unsigned c0 = b(i_);
    unsigned cp = 0;
    int extra = c0 >= 0xF0 ? 3 : c0 >= 0xE0 ? 2 : c0 >= 0xC0 ? 1 : -1;
    if (extra > 0) {
      cp = c0 & (0x3F >> extra);
      for (int k = 1; k <= extra; ++k) {
        if ((b(i_ + k) & 0xC0) != 0x80) extra = -1;
        cp = (cp << 6) | (b(i_ + k) & 0x3F);
      }
    }
    char s[32];
    if (extra < 0)
      std::snprintf(s, sizeof s, "(byte 0x%02X)", c0);
    else
      std::snprintf(s, sizeof s, "U+%04X", cp);
    return s;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(FileLoc{path_, line_, column_},
                     "TOML syntax error: " + what + " (only strings and comments may hold one)");
  }

  // toml++ tests the character after a backslash for whitespace (a line-ending backslash may
  // have spaces after it): a non-ASCII one is its undefined behaviour, and no valid escape.
  void no_non_ascii_escape() const {
    if (i_ < t_.size() && static_cast<unsigned char>(t_[i_]) >= 0x80)
      throw InputError(FileLoc{path_, line_, column_},
                       "TOML syntax error: a non-ASCII character " + code_point() +
                           " right after a backslash (not an escape sequence)");
  }

  // Up to the closing quote or the end of the line (toml++ reports an unterminated string).
  void single_line(char quote) {
    while (i_ < t_.size() && t_[i_] != '\n') {
      if (t_[i_] == quote) return advance();
      if (quote == '"' && t_[i_] == '\\') advance(), no_non_ascii_escape();
      if (i_ < t_.size() && t_[i_] != '\n') advance();
    }
  }

  void multi_line(char quote) {
    const std::string close(3, quote);
    while (i_ < t_.size()) {
      if (starts(close)) {
        skip(3);
        for (int k = 0; k < 2 && i_ < t_.size() && t_[i_] == quote; ++k) advance();
        return;
      }
      if (quote == '"' && t_[i_] == '\\') {
        advance();
        // A line-ending backslash: toml++ skips the whitespace after it, testing each
        // character, so the first one after it must not be non-ASCII.
        std::size_t j = i_;
        while (j < t_.size() && (t_[j] == ' ' || t_[j] == '\t')) ++j;
        if (j < t_.size() && (t_[j] == '\n' || t_[j] == '\r')) {
          while (i_ < t_.size() &&
                 (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r'))
            advance();
          if (i_ < t_.size() && static_cast<unsigned char>(t_[i_]) >= 0x80)
            throw InputError(FileLoc{path_, line_, column_},
                             "TOML syntax error: a non-ASCII character " + code_point() +
                                 " right after a line-ending backslash (put it on the line "
                                 "of the backslash or escape it)");
          continue;
        }
        // A backslash and whitespace: toml++ consumes the whitespace, testing each character,
        // before it finds that the line does not end there.
        if (j > i_ && j < t_.size() && static_cast<unsigned char>(t_[j]) >= 0x80) {
          while (i_ < j) advance();
          throw InputError(FileLoc{path_, line_, column_},
                           "TOML syntax error: a non-ASCII character " + code_point() +
                               " after a backslash and whitespace (not an escape sequence)");
        }
        no_non_ascii_escape();
        if (i_ < t_.size()) advance();  // the escaped character
        continue;
      }
      advance();
    }
  }

  std::string_view t_;
  const std::string& path_;
  std::size_t i_ = 0;
  int line_ = 1, column_ = 1;
};

}  // namespace

void prescan_toml(std::string_view text, const std::string& path) {
  Scanner(text, path).run();
}

}  // namespace pba
