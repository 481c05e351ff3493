// The repository is self-contained: no tracked file refers to a file outside it (a path into a
// sibling folder, design notes that are not part of the repository, an absolute path of some
// machine), and every Markdown link of README.md and docs/ resolves to a file of the
// repository, and to a heading of it where the link names one (GitHub's anchor rules).
#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include "tests/test_paths.h"

namespace pba {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = PBA_SOURCE_DIR;
const std::string kThisFile = "tests/repository/self_contained_test.cpp";

// Tracked files, relative to the root (git ls-files); a plain walk where git is unavailable.
std::vector<std::string> tracked_files() {
  std::vector<std::string> out;
  const std::string cmd = "git -C '" + kRoot.string() + "' ls-files -z 2>/dev/null";
  if (FILE* pipe = popen(cmd.c_str(), "r")) {
    std::string name;
    for (int c; (c = std::fgetc(pipe)) != EOF;) {
      if (c != 0) {
        name += static_cast<char>(c);
      } else if (!name.empty()) {
        out.push_back(name);
        name.clear();
      }
    }
    if (pclose(pipe) == 0 && !out.empty()) return out;
    out.clear();
  }
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && (name.starts_with(".") || name.starts_with("build"))) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file()) out.push_back(fs::relative(it->path(), kRoot).string());
  }
  return out;
}

// The file's text, or empty for binary files (a NUL byte in the first 8 KiB).
std::string text_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (text.substr(0, 8192).find('\0') != std::string::npos) return "";
  return text;
}

struct Hit {
  std::string file;
  int line;
  std::string what;
};

std::string describe(const std::vector<Hit>& hits) {
  std::string s;
  for (const Hit& h : hits)
    s += "  " + h.file + ":" + std::to_string(h.line) + ": " + h.what + "\n";
  return s;
}

int line_of(const std::string& text, std::size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

bool path_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
}

TEST(SelfContained, NoTrackedFileRefersOutsideTheRepository) {
  // Names of files that are not in the repository, and absolute paths of machines. (Spelled in
  // two parts so that this file does not match itself when the list is extended.)
  const std::vector<std::string> names = {
      std::string("../") + "shared", std::string("PAPER") + ".md", std::string("DESIGN") + ".md",
      std::string("docs/architecture") + ".md"};
  const std::vector<std::string> roots = {std::string("/wo") + "rk/", "/home/", "/tmp/", "/root/",
                                          "/Users/"};
  std::vector<Hit> hits;
  std::size_t files = 0;
  for (const std::string& file : tracked_files()) {
    if (file == kThisFile) continue;
    const std::string text = text_of(kRoot / file);
    if (text.empty()) continue;
    ++files;
    for (const std::string& n : names)
      for (std::size_t at = text.find(n); at != std::string::npos; at = text.find(n, at + 1))
        hits.push_back({file, line_of(text, at), "refers to '" + n + "', outside the repository"});
    for (const std::string& r : roots)
      for (std::size_t at = text.find(r); at != std::string::npos; at = text.find(r, at + 1))
        if (at == 0 || !path_char(text[at - 1]))
          hits.push_back({file, line_of(text, at), "absolute machine path '" + r + "...'"});
  }
  EXPECT_GT(files, 100u) << "the file list looks wrong";
  EXPECT_TRUE(hits.empty()) << hits.size() << " references outside the repository:\n"
                            << describe(hits);
}

// GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens.
std::string anchor_of(const std::string& heading) {
  std::string a;
  for (char c : heading) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x80 || std::isalnum(u) || c == '-' || c == '_')
      a += static_cast<char>(std::tolower(u));
    else if (c == ' ')
      a += '-';
  }
  return a;
}

// Anchors of every heading of a Markdown file (outside fenced code), with GitHub's -1, -2 for
// repeated headings.
std::set<std::string> anchors(const std::string& text) {
  std::set<std::string> out;
  std::istringstream in(text);
  bool fenced = false;
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("```")) fenced = !fenced;
    if (fenced || !line.starts_with("#")) continue;
    const std::size_t start = line.find_first_not_of('#');
    if (start == std::string::npos || line[start] != ' ') continue;
    const std::string base = anchor_of(line.substr(start + 1));
    std::string a = base;
    for (int k = 1; out.count(a); ++k) a = base + "-" + std::to_string(k);
    out.insert(a);
  }
  return out;
}

TEST(SelfContained, EveryDocLinkResolves) {
  std::vector<std::string> docs;
  for (const std::string& file : tracked_files())
    if (file == "README.md" || (file.starts_with("docs/") && file.ends_with(".md")))
      docs.push_back(file);
  ASSERT_FALSE(docs.empty());
  // [text](target) and ![alt](target), target without spaces, optional "title".
  const std::regex link(R"(!?\[[^\]]*\]\(([^)\s]+)(\s+"[^"]*")?\))");
  std::vector<Hit> hits;
  int links = 0;
  for (const std::string& file : docs) {
    const std::string text = text_of(kRoot / file);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link);
         it != std::sregex_iterator(); ++it) {
      const std::string target = (*it)[1];
      if (target.starts_with("http://") || target.starts_with("https://") ||
          target.starts_with("mailto:"))
        continue;
      ++links;
      const std::size_t hash = target.find('#');
      const std::string path = target.substr(0, hash);
      const std::string anchor = hash == std::string::npos ? "" : target.substr(hash + 1);
      const fs::path resolved = path.empty() ? kRoot / file : (kRoot / file).parent_path() / path;
      const int line = line_of(text, static_cast<std::size_t>(it->position()));
      const fs::path inside = fs::weakly_canonical(resolved);
      const std::string rel = fs::relative(inside, fs::weakly_canonical(kRoot)).string();
      if (rel.starts_with("..")) {
        hits.push_back({file, line, "'" + target + "' leads outside the repository"});
      } else if (!fs::exists(inside)) {
        hits.push_back({file, line, "'" + target + "': no such file"});
      } else if (!anchor.empty() && inside.extension() == ".md" &&
                 !anchors(text_of(inside)).count(anchor)) {
        hits.push_back({file, line, "'" + target + "': no heading with that anchor"});
      }
    }
  }
  EXPECT_GT(links, 5) << "the link pattern looks wrong";
  EXPECT_TRUE(hits.empty()) << hits.size() << " broken links:\n" << describe(hits);
}

TEST(SelfContained, AnchorsFollowGitHubsRules) {
  EXPECT_EQ(anchor_of("Robustness: fuzzing, sanitizers, faults"),
            "robustness-fuzzing-sanitizers-faults");
  EXPECT_EQ(anchor_of("`[object.material]`"), "objectmaterial");
  const std::set<std::string> a = anchors("# A\n```\n# not a heading\n```\n## A\n#nope\n");
  EXPECT_EQ(a, (std::set<std::string>{"a", "a-1"}));
}

}  // namespace
}  // namespace pba
