// The checkpoint's and the cache manifest's text headers (pipeline/header_lines.h): the lines as
// read, and what pba says of a header from another version or with a line it cannot read.
#include "pipeline/header_lines.h"

#include <gtest/gtest.h>

#include "e2e_util.h"
#include "util/version.h"

namespace pba {
namespace {

using e2e::describe;
using std::string_literals::operator""s;
using e2e::TempDir;
namespace fs = std::filesystem;

TEST(HeaderLines, WordsValuesKeysAndVersion) {
  HeaderLines h("head 1\nframe 7\nkey a.b = [1, 2]\nkey broken\nversion 0.0-other\nversion "s +
                pba_version() + "\n");
  EXPECT_EQ(h.line(), "head 1");
  std::map<std::string, std::string> keys;
  ASSERT_TRUE(h.next());
  int frame = 0;
  h.values() >> frame;
  EXPECT_EQ(h.word(), "frame");
  EXPECT_EQ(frame, 7);
  ASSERT_TRUE(h.next());
  EXPECT_TRUE(h.read_key(keys));
  EXPECT_EQ(keys["a.b"], "[1, 2]");
  ASSERT_TRUE(h.next());
  EXPECT_FALSE(h.read_key(keys));
  ASSERT_TRUE(h.next());
  EXPECT_EQ(h.version_mismatch(), "pba 0.0-other, this is pba "s + pba_version());
  ASSERT_TRUE(h.next());
  EXPECT_EQ(h.version_mismatch(), "");
  EXPECT_FALSE(h.next());
  EXPECT_EQ(key_lines(keys), "key a.b = [1, 2]\n");
}

const std::string kJob = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

e2e::ProcessResult pba(std::vector<std::string> args, const TempDir& tmp) {
  args.insert(args.end(), {"--quiet", "--set", "simulation.duration=0.1"});
  return e2e::run_pba(args, tmp.path());
}

TEST(HeaderLines, ACheckpointThatCannotBeReadIsRefusedNamingTheLine) {
  TempDir tmp;
  const std::string again = "; start again without --resume (or with another --cache)";
  for (const auto& [header, message] : std::vector<std::pair<std::string, std::string>>{
           {"version 0.0-other\n", "written by pba 0.0-other, this is pba "s + pba_version()},
           {"key young\n", "bad line: key young"},
           {"cached 1 x\n", "bad line: cached 1 x"}}) {
    const fs::path dir = tmp.path() / "cache";
    fs::create_directories(dir);
    e2e::write_text((dir / "checkpoint.pbak").string(), "pba-checkpoint 5\n" + header + "end\n");
    const e2e::ProcessResult r = pba({"simulate", kJob, "--cache", dir.string(), "--resume"}, tmp);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find((dir / "checkpoint.pbak").string() + ": " + message + again),
              std::string::npos)
        << describe(r);
  }
}

// A checkpoint from a pba whose state had another layout is refused by its first line.
TEST(HeaderLines, ACheckpointOfAnotherFormatIsRefused) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "cache";
  fs::create_directories(dir);
  e2e::write_text((dir / "checkpoint.pbak").string(),
                  "pba-checkpoint 3\nversion "s + pba_version() + "\nend\n");
  const e2e::ProcessResult r = pba({"simulate", kJob, "--cache", dir.string(), "--resume"}, tmp);
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("a checkpoint in another format (pba-checkpoint 3, this pba reads "
                       "pba-checkpoint 5)"),
            std::string::npos)
      << describe(r);
}

TEST(HeaderLines, AManifestThatCannotBeReadIsRefusedNamingTheLine) {
  TempDir tmp;
  const fs::path cache = tmp.path() / "cache";
  const e2e::ProcessResult made = pba({"simulate", kJob, "--cache", cache.string()}, tmp);
  ASSERT_EQ(made.exit_code, 0) << describe(made);
  const std::string manifest = e2e::read_text((cache / "manifest.txt").string());
  const std::size_t version = manifest.find("\nversion ") + 1, key = manifest.find("\nkey ") + 1,
                    frame = manifest.find("\nframe 0 ") + 1;
  const auto line_at = [&](std::size_t at) {
    return manifest.substr(at, manifest.find('\n', at) - at);
  };
  const std::string key_line = line_at(key);
  for (const auto& [from, to, message] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {line_at(version), "version 0.0-other",
            "made by pba 0.0-other, this is pba "s + pba_version() + "; simulate again"},
           {key_line, key_line.substr(0, key_line.find(" = ")),
            "bad manifest line: " + key_line.substr(0, key_line.find(" = "))},
           {line_at(frame), "frame 0 x", "bad manifest line: frame 0 x"}}) {
    std::string changed = manifest;
    changed.replace(changed.find(from), from.size(), to);
    e2e::write_text((cache / "manifest.txt").string(), changed);
    const e2e::ProcessResult r = pba({"render", kJob, "--from-cache", cache.string(), "--png-dir",
                                      (tmp.path() / "png").string()},
                                     tmp);
    EXPECT_EQ(r.exit_code, 2) << describe(r);
    EXPECT_NE(r.err.find("--from-cache " + cache.string() + ": " + message), std::string::npos)
        << describe(r);
  }
}

}  // namespace
}  // namespace pba
