#include "util/error.h"

#include <gtest/gtest.h>

namespace pba {

TEST(FileLoc, FormatsFileLineColumn) {
  FileLoc loc{"job.toml", 12, 3};
  EXPECT_EQ(loc.str(), "job.toml:12:3");
  InputError e(loc, "bad");
  EXPECT_STREQ(e.what(), "job.toml:12:3: bad");
}

TEST(Check, PrintsBothValues) {
  try {
    PBA_CHECK_LT(3, 2);
    FAIL();
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("(3 vs 2)"), std::string::npos);
  }
}

}  // namespace pba
