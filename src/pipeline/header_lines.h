// The text headers of the checkpoint and of the cache manifest: a first line naming the format,
// then "word values..." lines, read here one at a time.
#pragma once

#include <map>
#include <sstream>
#include <string>

namespace pba {

// The physics keys as "key NAME = VALUE" lines, which HeaderLines::read_key reads.
std::string key_lines(const std::map<std::string, std::string>& keys);

class HeaderLines {
 public:
  // `text`: the header; its first line (the format's name) is checked by the caller.
  explicit HeaderLines(const std::string& text);

  bool next();  // the next line; false at the end
  const std::string& line() const { return line_; }
  const std::string& word() const { return word_; }
  std::istringstream& values() { return values_; }  // the rest of the line, after the word

  // A "key NAME = VALUE" line, into keys (physics keys); false if it has no " = ".
  bool read_key(std::map<std::string, std::string>& keys) const;
  // A "version V" line: "" if V is this pba's, else "pba V, this is pba W".
  std::string version_mismatch();

 private:
  std::istringstream in_;
  std::string line_, word_;
  std::istringstream values_;
};

}  // namespace pba
