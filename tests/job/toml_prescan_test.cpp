// The prescan that keeps toml++ 3.3.0 away from its undefined behaviour (job/toml_prescan.h):
// non-ASCII text in strings and comments passes, anywhere else it is a located InputError.
#include "job/toml_prescan.h"

#include <gtest/gtest.h>

#include <string>

#include "util/error.h"

namespace pba {
namespace {

std::string error_of(const std::string& text) {
  try {
    prescan_toml(text, "job.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlPrescan, NonAsciiInStringsAndCommentsPasses) {
  for (const char* doc : {
           "name = \"caf\xc3\xa9\" # \xc3\xa9t\xc3\xa9\n",
           "name = 'caf\xc3\xa9'\n",
           "\"k\xc3\xa9y\" = 1\n",
           "a.\"k\xc3\xa9y\".b = 1\n",
           "[t.\"\xc3\xa9\"]\nx = 1\n",
           "x = [\n  \"\xc3\xa9\", # \xc3\xa9\n  '\xd0\xaa',\n]\n",
           "t = { \"\xc3\xa9\" = \"\xc3\xa9\", b = '\xc3\xa9' }\n",
           "s = \"\"\"\nmulti \xc3\xa9 \\\" \"\"\"\nl = '''\xc3\xa9\n'''\n",
           "s = \"\"\"\\\n  ascii first \xc3\xa9\"\"\"\n",
           "s = \"ends with quotes \"\"\"\"\" x = 1\n",
           "\xef\xbb\xbfx = 1\n",  // a byte order mark
           "x = [-1, \"\xc3\xa9\", [2.5e3,\"\xc3\xa9\"], {a = 1, b = \"\xc3\xa9\"}]\n",
           "d = 1979-05-27 07:32:00 # \xc3\xa9\nt = true\n",
       })
    EXPECT_EQ(error_of(doc), "") << doc;
}

TEST(TomlPrescan, NonAsciiElsewhereIsALocatedError) {
  EXPECT_NE(error_of("x = 1 \xc2\xa0\n")
                .find("job.toml:1:7: TOML syntax error: a non-ASCII "
                      "character U+00A0 outside a string"),
            std::string::npos);
  EXPECT_NE(error_of("a = 1\nb = [0, 2, \xd0\xaa]\n").find("job.toml:2:12:"), std::string::npos);
  // A quote after a bare value opens no string: toml++ reads on over it.
  EXPECT_NE(error_of("x = 0.0\"\"\"\xcb\x99\n").find("U+02D9"), std::string::npos);
  EXPECT_NE(error_of("x = 1.\"\xcb\x99\"\n").find("U+02D9"), std::string::npos);
  // Nor one after a second '=' (found by fuzz_job: toml++ reached TOML_UNREACHABLE).
  EXPECT_NE(error_of("a = 1.=\"\xcb\x99\x02\n").find("U+02D9"), std::string::npos);
  // Nor a non-ASCII character right after a backslash in a string (fuzz_job: toml++ tests it
  // for whitespace).
  EXPECT_NE(error_of("s = \"\"\"x\\\xef\xbb\xaf\"\"\"\n")
                .find("job.toml:1:10: TOML syntax error: a "
                      "non-ASCII character U+FEEF right "
                      "after a backslash"),
            std::string::npos);
  EXPECT_NE(error_of("s = \"x\\\xc3\xa9\"\n").find("U+00E9 right after a backslash"),
            std::string::npos);
  EXPECT_NE(error_of("s = \"\"\"\\\n\xc2\xa7\"\"\"\n")
                .find("job.toml:2:1: TOML syntax error: a "
                      "non-ASCII character U+00A7 right after "
                      "a line-ending backslash"),
            std::string::npos);
  EXPECT_NE(error_of("k\xc3\xa9y = 1\n").find("U+00E9"), std::string::npos);
  // Nor a quote after brackets inside a bare value (fuzz_job, issue 13: toml++ reads "-[[[" on
  // as one value, then tests the character in the quotes for whitespace).
  EXPECT_NE(error_of("a = [-[[[\"\xc3\xa9\"]]]\n")
                .find("job.toml:1:11: TOML syntax error: a "
                      "non-ASCII character U+00E9"),
            std::string::npos);
  EXPECT_NE(error_of("a = 1{\"\xc3\xa9\"}\n").find("U+00E9"), std::string::npos);
  // Nor one after a backslash and a tab in a multi-line string (fuzz_job, this session: toml++
  // consumes the whitespace after a backslash, testing each character).
  EXPECT_NE(
      error_of("s = \"\"\"x\\\t\xc3\xa9\"\"\"\n").find("U+00E9 after a backslash and whitespace"),
      std::string::npos);
}

}  // namespace
}  // namespace pba
