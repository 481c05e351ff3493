// pba sweep through the built binary: the CSV holds what the single runs write, a variant that
// fails is reported while the others complete, a second run skips the complete ones, and bad
// --vary options are refused (exit 2) before anything runs.
#include <gtest/gtest.h>

#include <sstream>

#include "../pipeline/e2e_util.h"
#include "app/sweep_collect.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::run_pba;
using e2e::TempDir;
namespace fs = std::filesystem;

const std::string kTiny = e2e::source_dir() + "/tests/slurm/tiny_drop.toml";

// The CSV as rows of fields (RFC 4180: quoted fields, doubled quotes; no line breaks inside).
std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(e2e::read_text(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        f.back() += '"', ++i;
      else if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        f.emplace_back();
      else
        f.back() += c;
    }
    rows.push_back(f);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// young 2e4 and 6e4 run; phyxel_spacing 1e-4 is a valid value, but 3e9 phyxels fit in no
// memory: the run refuses it (exit 2) and the sweep goes on.
const std::vector<std::string> kSweep = {"sweep",  kTiny,
                                         "--vary", "object[0].material.young=2e4,6e4",
                                         "--vary", "object[0].phyxel_spacing=0.04,1e-4",
                                         "--jobs", "2"};

TEST(Sweep, CsvHoldsTheSingleRunsAndTheFailedVariant) {
  TempDir tmp;
  std::vector<std::string> args = kSweep;
  args.insert(args.end(), {"-o", tmp.file("sw")});
  const ProcessResult r = run_pba(args, tmp.path(), {}, 300);
  ASSERT_EQ(r.exit_code, 1) << describe(r);  // not every variant succeeded
  EXPECT_NE(r.err.find("2 of 4 variants ok"), std::string::npos) << r.err;

  const auto rows = read_csv(tmp.file("sw/results.csv"));
  ASSERT_EQ(rows.size(), 5u);
  const auto& h = rows[0];
  EXPECT_EQ(h[0], "variant");
  EXPECT_EQ(h[1], "object[0].material.young");
  const std::size_t status = column(h, "status"), code = column(h, "exit_code"),
                    error = column(h, "error");
  int ok = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), h.size()) << i;
    if (row[2] == "1e-4") {
      EXPECT_EQ(row[status], "failed");
      EXPECT_EQ(row[code], "2");
      EXPECT_NE(row[error].find("memory"), std::string::npos) << row[error];
      continue;
    }
    ++ok;
    EXPECT_EQ(row[status], "ok");
    // The same run by hand: every statistic but the timings is the same text.
    const std::string stats = tmp.file("single" + std::to_string(i) + ".json");
    const ProcessResult s = run_pba(
        {"simulate", kTiny, "--set", "object[0].material.young=" + row[1], "--set",
         "object[0].phyxel_spacing=" + row[2], "--stats", stats, "--threads", "1", "--quiet"},
        tmp.path());
    ASSERT_EQ(s.exit_code, 0) << describe(s);
    const std::string json = e2e::read_text(stats);
    for (const char* k : {"phyxels", "surfels", "neighbors_mean", "frames", "time_step", "substeps",
                          "phyxel_steps"}) {
      EXPECT_FALSE(json_number(json, k).empty()) << k;
      EXPECT_EQ(row[column(h, k)], json_number(json, k)) << k << " of " << row[0];
    }
  }
  EXPECT_EQ(ok, 2);
  // The two young moduli are different jobs: the sweep did not run one twice.
  EXPECT_NE(e2e::read_text(tmp.file("sw/" + rows[1][0] + "/job.toml")),
            e2e::read_text(tmp.file("sw/" + rows[3][0] + "/job.toml")));
}

TEST(Sweep, RerunSkipsCompleteVariantsAndRetriesFailedOnes) {
  TempDir tmp;
  std::vector<std::string> args = kSweep;
  args.insert(args.end(), {"-o", tmp.file("sw")});
  ASSERT_EQ(run_pba(args, tmp.path(), {}, 300).exit_code, 1);
  const std::string done = tmp.file("sw/object0.material.young=2e4,object0.phyxel_spacing=0.04");
  const std::string failed = tmp.file("sw/object0.material.young=2e4,object0.phyxel_spacing=1e-4");
  ASSERT_TRUE(fs::exists(done + "/status"));
  ASSERT_TRUE(fs::exists(failed + "/status"));
  // A run rewrites a variant's log: these lines stay only where nothing ran again.
  e2e::write_text(done + "/log.txt", "kept\n");
  e2e::write_text(failed + "/log.txt", "kept\n");
  const ProcessResult r = run_pba(args, tmp.path(), {}, 300);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find("2 to run, 2 complete"), std::string::npos) << r.err;
  EXPECT_EQ(e2e::read_text(done + "/log.txt"), "kept\n");
  EXPECT_NE(e2e::read_text(failed + "/log.txt"), "kept\n");
  EXPECT_EQ(read_csv(tmp.file("sw/results.csv")).size(), 5u);

  // Another --set changes every variant's job: nothing counts as complete any more.
  args.insert(args.end(), {"--set", "simulation.seed=8"});
  const ProcessResult again = run_pba(args, tmp.path(), {}, 300);
  EXPECT_NE(again.err.find("4 to run, 0 complete"), std::string::npos) << again.err;
}

// A variant the simulator stops (a NaN injected by the test hook, as an instability would be)
// is exit 1 with the message naming frame, time and phyxel.
TEST(Sweep, UnstableVariantIsReportedWithItsMessage) {
  TempDir tmp;
  const ProcessResult r =
      run_pba({"sweep", kTiny, "--vary", "object[0].material.young=2e4,6e4", "-o", tmp.file("sw")},
              tmp.path(), {{"PBA_TEST_INJECT_NAN", "3:5"}}, 300);
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  const auto rows = read_csv(tmp.file("sw/results.csv"));
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][column(rows[0], "status")], "failed");
    EXPECT_EQ(rows[i][column(rows[0], "exit_code")], "1");
    EXPECT_EQ(rows[i][column(rows[0], "error")].rfind("frame 3: simulation became unstable", 0), 0u)
        << rows[i][column(rows[0], "error")];
    EXPECT_EQ(rows[i][column(rows[0], "phyxels")], "");
  }
}

TEST(Sweep, BadVaryIsRefusedBeforeAnythingRuns) {
  TempDir tmp;
  struct Case {
    std::string vary, expect;
  };
  for (const Case& c :
       {Case{"object[0].material.young", "--vary object[0].material.young: no '='"},
        Case{"object[0].material.young=1e5,,2e5", "an empty value"},
        Case{"object[0].material.yung=1e5,2e5", "yung"},
        Case{"object[0].material.young=-1,-2", "--vary object[0].material.young=-1"}}) {
    const ProcessResult r =
        run_pba({"sweep", kTiny, "--vary", c.vary, "-o", tmp.file("sw")}, tmp.path());
    EXPECT_EQ(r.exit_code, 2) << c.vary << "\n" << describe(r);
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp.file("sw/results.csv"))) << c.vary;
  }
}

}  // namespace
}  // namespace pba
