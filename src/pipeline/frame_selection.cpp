#include "pipeline/frame_selection.h"

#include <sstream>

#include "util/error.h"

namespace pba {

namespace {

[[noreturn]] void fail(const std::string& text, const std::string& what) {
  throw InputError("--frames '" + text + "': " + what);
}

constexpr const char* kSyntax = "expected N, A:B (frames A to B-1), A: or :B";

// A non-negative decimal number, or -1 when `s` is empty and `may_be_empty`.
int number(const std::string& text, const std::string& s, bool may_be_empty) {
  if (s.empty() && may_be_empty) return -1;
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    fail(text, std::string(kSyntax) + ", got '" + s + "' where a frame number belongs");
  return std::stoi(s);
}

}  // namespace

std::vector<int> parse_frame_selection(const std::string& text, int frame_count, bool one_range) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) items.push_back(item);
  if (items.empty() || text.back() == ',') fail(text, kSyntax);
  if (one_range && items.size() > 1)
    fail(text, "render takes one range (" + std::string(kSyntax) + "); lists are for figure");
  const std::string frames = "the job has " + std::to_string(frame_count) + " frames, 0 to " +
                             std::to_string(frame_count - 1);
  std::vector<int> out;
  for (const std::string& item : items) {
    const std::size_t colon = item.find(':');
    int a = 0, b = 0;
    if (colon == std::string::npos) {
      a = number(text, item, false);
      if (a >= frame_count)
        fail(text, "frame " + std::to_string(a) + " is past the end (" + frames + ")");
      b = a + 1;
    } else {
      if (item.find(':', colon + 1) != std::string::npos) fail(text, kSyntax);
      a = number(text, item.substr(0, colon), true);
      b = number(text, item.substr(colon + 1), true);
      if (a < 0) a = 0;
      if (b < 0) b = frame_count;
      if (a >= frame_count)
        fail(text, "start " + std::to_string(a) + " is past the end (" + frames + ")");
      if (b > frame_count)
        fail(text, "end " + std::to_string(b) + " is past the end (" + frames + "; " +
                       std::to_string(a) + ":" + std::to_string(frame_count) +
                       " goes to the last one)");
      if (b <= a) fail(text, "expected A < B in A:B, got an empty range");
    }
    if (!out.empty() && a <= out.back()) fail(text, "expected ascending frames without repeats");
    for (int k = a; k < b; ++k) out.push_back(k);
  }
  return out;
}

}  // namespace pba
