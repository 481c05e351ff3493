#include "pipeline/header_lines.h"

#include "util/version.h"

namespace pba {

std::string key_lines(const std::map<std::string, std::string>& keys) {
  std::string lines;
  for (const auto& [key, value] : keys) lines += "key " + key + " = " + value + "\n";
  return lines;
}

HeaderLines::HeaderLines(const std::string& text) : in_(text) {
  std::getline(in_, line_);
}

bool HeaderLines::next() {
  if (!std::getline(in_, line_)) return false;
  values_ = std::istringstream(line_);
  word_.clear();
  values_ >> word_;
  return true;
}

bool HeaderLines::read_key(std::map<std::string, std::string>& keys) const {
  const std::size_t eq = line_.find(" = ");
  if (eq == std::string::npos) return false;
  keys[line_.substr(4, eq - 4)] = line_.substr(eq + 3);
  return true;
}

std::string HeaderLines::version_mismatch() {
  std::string v;
  values_ >> v;
  if (v == pba_version()) return "";
  return "pba " + v + ", this is pba " + pba_version();
}

}  // namespace pba
