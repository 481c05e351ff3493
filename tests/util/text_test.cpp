// shorten(): control characters escaped, long text cut with its length, UTF-8 kept whole.
#include "util/text.h"

#include <gtest/gtest.h>

#include <string>

namespace pba {
namespace {

TEST(Shorten, KeepsShortTextAndEscapesControlCharacters) {
  EXPECT_EQ(shorten("young"), "young");
  EXPECT_EQ(shorten(std::string("a\0b", 3)), "a\\u0000b");
  EXPECT_EQ(shorten("tab\there\n"), "tab\\u0009here\\u000A");
}

TEST(Shorten, CutsLongTextWithItsLength) {
  const std::string s(1000, 'x');
  EXPECT_EQ(shorten(s, 4), "xxxx... (1000 bytes)");
  EXPECT_EQ(shorten(s).size(), kMaxShownChars + std::string("... (1000 bytes)").size());
}

TEST(Shorten, DoesNotCutAUtf8SequenceInTwo) {
  // "é" is two bytes: cut after 3 bytes it would leave half of the second one.
  EXPECT_EQ(shorten("a\xC3\xA9\xC3\xA9", 3), "a\xC3\xA9... (5 bytes)");
  EXPECT_EQ(shorten("ab\xC3\xA9", 3), "ab... (4 bytes)");
}

}  // namespace
}  // namespace pba
