// --frames, the same for render and figure. A selection is a comma-separated list of items:
//   N     the one frame N
//   A:B   frames A to B-1 (half-open, like Python)
//   A:    frames A to the last one
//   :B    frames 0 to B-1
// Numbers are decimal digits only (no sign, no spaces). Frames are 0 to frame_count - 1; an
// end past the job's frames, an empty range and a list that is not ascending are errors.
// render takes one item (a contiguous run of frames), figure any list.
#pragma once

#include <string>
#include <vector>

namespace pba {

// The selected frames, ascending. InputError "--frames 'TEXT': ..." on anything else.
std::vector<int> parse_frame_selection(const std::string& text, int frame_count, bool one_range);

}  // namespace pba
