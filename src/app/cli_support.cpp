#include "app/cli_support.h"

#include <algorithm>

#include "job/suggest.h"
#include "util/error.h"

namespace pba {

namespace fs = std::filesystem;

int parse_count(const std::string& text, const std::string& option) {
  if (text.empty() || text.size() > 6 || text.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(option + ": expected a count >= 0, got '" + text + "'");
  return std::stoi(text);
}

std::string unknown_subcommand_message(const std::string& word,
                                       const std::vector<std::string>& subcommands) {
  std::string m = "unknown subcommand '" + word + "'";
  if (const auto near = closest_match(word, subcommands)) m += " (did you mean '" + *near + "'?)";
  m += "; subcommands:";
  for (const std::string& s : subcommands) m += " " + s;
  return m;
}

void check_no_clobber(const std::vector<std::string>& files,
                      const std::vector<std::pair<std::string, std::string>>& dirs) {
  std::error_code ec;
  for (const std::string& f : files)
    if (!f.empty() && fs::exists(f, ec))
      throw InputError(f + ": exists, and --no-clobber refuses to overwrite it");
  for (const auto& [dir, prefix] : dirs) {
    if (dir.empty() || !fs::is_directory(dir, ec)) continue;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().filename().string().rfind(prefix, 0) == 0)
        throw InputError(e.path().string() + ": exists, and --no-clobber refuses to overwrite it");
  }
}

std::vector<std::string> files_left(const std::vector<std::string>& dirs,
                                    fs::file_time_type since) {
  std::vector<std::string> lines;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (dir.empty() || !fs::is_directory(dir, ec)) continue;
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file(ec) && e.last_write_time(ec) >= since)
        names.push_back(e.path().filename().string());
    if (names.empty()) continue;
    std::sort(names.begin(), names.end());
    std::string line = dir + ": " + std::to_string(names.size()) +
                       (names.size() == 1 ? " file, " + names[0]
                                          : " files, " + names.front() + " to " + names.back());
    lines.push_back(line);
  }
  return lines;
}

}  // namespace pba
