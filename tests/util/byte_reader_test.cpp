// ByteReader: reads in order, refuses to read past the end with the reader's own message, and
// takes nothing for an empty read (where the destination may be null).
#include "util/byte_reader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace pba {
namespace {

TEST(ByteReader, ReadsInOrderUntilDone) {
  const std::string bytes("\x01\x02\x03\x04\x05", 5);
  ByteReader in(bytes, "x: short");
  std::uint8_t first = 0;
  std::uint32_t rest = 0;
  in.take(&first, 1);
  EXPECT_EQ(first, 1);
  EXPECT_EQ(in.left(), 4u);
  in.take(&rest, 4);
  EXPECT_EQ(rest, 0x05040302u);  // little endian, as the formats are
  EXPECT_TRUE(in.done());
  in.take(nullptr, 0);  // an empty vector's data()
  EXPECT_TRUE(in.done());
}

TEST(ByteReader, ReadingPastTheEndIsAnInputErrorWithItsMessage) {
  const std::string bytes("abc");
  ByteReader in(bytes, "frame_00002.pbac: truncated cache frame");
  char two[2];
  in.take(two, 2);
  std::uint32_t four = 0;
  try {
    in.take(&four, 4);
    FAIL() << "read past the end";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "frame_00002.pbac: truncated cache frame");
  }
  EXPECT_EQ(in.left(), 1u) << "a refused read consumes nothing";
}

}  // namespace
}  // namespace pba
