// Command-line changes to a job: `--set key.path=value` (and -o / --png-dir, which set
// output.video / output.frames) are applied to the parsed TOML tree before the job is read, so
// an override is checked by the same rules as the file. Its errors name the option instead of
// FILE:LINE:COLUMN: "--set render.width=abc: render.width: expected an integer ..., got ...".
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

namespace pba {

struct Override {
  std::string key;     // "render.width", "object[1].material.young"
  std::string value;   // TOML value text ("640", "[0, 1, 0]", "true"); bare text is a string
  std::string source;  // what messages name: "--set render.width=640", "-o out.mp4"
  bool erase = false;  // remove the key instead (the job output that -o / --png-dir replace)
};

// "key.path=value" as given to --set; InputError naming --set when there is no '='.
Override parse_set_option(const std::string& text);

// Sets each override's key in `root`, creating missing tables; `object[1]` must name an
// existing [[object]] table. Later overrides of the same key win.
void apply_overrides(toml::table& root, const std::vector<Override>& overrides);

}  // namespace pba
