// --frames: the documented syntax and nothing else, ends inside the job's frames.
#include "pipeline/frame_selection.h"

#include <gtest/gtest.h>

#include "util/error.h"

namespace pba {
namespace {

std::vector<int> sel(const std::string& s, bool one = false) {
  return parse_frame_selection(s, 31, one);
}
std::string error_of(const std::string& s, bool one = false) {
  try {
    sel(s, one);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FrameSelection, DocumentedForms) {
  EXPECT_EQ(sel("3"), (std::vector<int>{3}));
  EXPECT_EQ(sel("2:5"), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(sel("28:"), (std::vector<int>{28, 29, 30}));
  EXPECT_EQ(sel(":2"), (std::vector<int>{0, 1}));
  EXPECT_EQ(sel("0:31").size(), 31u);
  EXPECT_EQ(sel("0,10,20:22,30"), (std::vector<int>{0, 10, 20, 21, 30}));
}

TEST(FrameSelection, EverythingElseIsRefused) {
  for (const char* bad : {"0-2", "0:-5", "1:2:3", "0x10", "", ",", "1,", " 1", "+1", "1.0", "a:b",
                          "5:5", "6:5", "3,2", "3,3", "31", "0:1000", "40:"})
    EXPECT_NE(error_of(bad), "") << "'" << bad << "' was accepted";
  EXPECT_EQ(error_of("0:1000"),
            "--frames '0:1000': end 1000 is past the end (the job has 31 frames, 0 to 30; 0:31 "
            "goes to the last one)");
  EXPECT_NE(error_of("0-2").find("expected N, A:B"), std::string::npos);
  EXPECT_NE(error_of("1,2", true).find("render takes one range"), std::string::npos);
}

}  // namespace
}  // namespace pba
