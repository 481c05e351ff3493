// The command line through the built binary: validate (every bad job of tests/jobs/bad/ and a
// good one), output-path and codec errors of render, compare, unknown subcommands and info.
// Exit codes: 0 ok, 1 outside tolerance (compare), 2 bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <regex>
#include <string>

#include "../pipeline/e2e_util.h"
#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "video/png_io.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::run_pba;
using e2e::TempDir;
namespace fs = std::filesystem;

const std::string kSphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

std::string first_line(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  return line;
}

// Every bad job, through `pba validate` and `pba render`: exit code 2, the expected message
// on stderr, nothing on stdout (validate), and no file left behind (render runs in an empty
// working directory, where the jobs' relative output paths point). Sharded so ctest spreads
// the ~250 process starts over the cores.
constexpr int kBadJobShards = 8;
class BadJobs : public ::testing::TestWithParam<int> {};
INSTANTIATE_TEST_SUITE_P(Cli, BadJobs, ::testing::Range(0, kBadJobShards));

TEST(Cli, BadJobCorpusCoversEveryRule) {
  std::size_t n = 0;
  for (const std::string& name : e2e::list_dir(fs::path(e2e::source_dir()) / "tests/jobs/bad"))
    n += fs::path(name).extension() == ".toml";
  EXPECT_GE(n, 120u) << "tests/jobs/bad/ should hold one job per rule";
}

TEST_P(BadJobs, FailValidationAndRenderWithTheirMessage) {
  TempDir tmp;
  const fs::path bad = fs::path(e2e::source_dir()) / "tests" / "jobs" / "bad";
  struct Case {
    std::string name, expect;
    fs::path cwd;
    std::unique_ptr<e2e::Child> validate, render;
  };
  std::vector<Case> cases;
  int index = 0;
  for (const std::string& name : e2e::list_dir(bad)) {
    if (fs::path(name).extension() != ".toml") continue;
    if (index++ % kBadJobShards != GetParam()) continue;
    const std::string line = first_line((bad / name).string());
    const std::string tag = "# expect: ";
    ASSERT_EQ(line.rfind(tag, 0), 0u) << name << ": first line is not '# expect: ...'";
    ASSERT_GT(line.size(), tag.size()) << name;
    cases.push_back(
        {name, line.substr(tag.size()), tmp.path() / ("run_" + name), nullptr, nullptr});
    fs::create_directories(cases.back().cwd);
  }
  const fs::path capture = tmp.path() / "capture";
  fs::create_directories(capture);
  // A few children at a time: start-up (dynamic linking) dominates, not the parse.
  constexpr std::size_t kBatch = 3;
  for (std::size_t b = 0; b < cases.size(); b += kBatch) {
    const std::size_t e = std::min(cases.size(), b + kBatch);
    for (std::size_t i = b; i < e; ++i) {
      const std::string job = (bad / cases[i].name).string();
      cases[i].validate =
          std::make_unique<e2e::Child>(std::vector<std::string>{"validate", job}, capture);
      e2e::ChildOptions in_case_dir;
      in_case_dir.cwd = cases[i].cwd;
      cases[i].render =
          std::make_unique<e2e::Child>(std::vector<std::string>{"render", job, "--quiet"}, capture,
                                       std::map<std::string, std::string>{}, in_case_dir);
    }
    for (std::size_t i = b; i < e; ++i) {
      const Case& c = cases[i];
      const ProcessResult v = c.validate->wait();
      EXPECT_EQ(v.exit_code, 2) << c.name << " (validate)\n" << describe(v);
      EXPECT_NE(v.err.find(c.expect), std::string::npos)
          << c.name << " (validate): stderr lacks '" << c.expect << "'\n"
          << describe(v);
      EXPECT_EQ(v.out, "") << c.name << ": a failed validate prints nothing on stdout";
      const ProcessResult r = c.render->wait();
      EXPECT_EQ(r.exit_code, 2) << c.name << " (render)\n" << describe(r);
      EXPECT_NE(r.err.find(c.expect), std::string::npos)
          << c.name << " (render): stderr lacks '" << c.expect << "'\n"
          << describe(r);
      EXPECT_EQ(e2e::join(e2e::list_dir(c.cwd)), "") << c.name << ": render left files behind";
    }
  }
}

TEST(Cli, GoodJobValidatesAndPrintsPhyxelCount) {
  TempDir tmp;
  const std::string job = e2e::source_dir() + "/tests/jobs/good/minimal.toml";
  const ProcessResult r = run_pba({"validate", job}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const Scene scene = build_scene(load_job(job));
  ASSERT_EQ(scene.objects.size(), 1u);
  const std::size_t n = scene.objects[0].phyxels;
  EXPECT_GT(n, 50u);
  EXPECT_NE(r.out.find("valid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": " + std::to_string(n) + " phyxels"), std::string::npos)
      << "expected the phyxel count " << n << " in:\n"
      << r.out;
}

// Render errors about the output: exit 2, the message names the path, and nothing appears.
class OutputError : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = tmp_.path() / "out";
    fs::create_directories(out_);
    e2e::write_text((out_ / "regular").string(), "a regular file\n");
    fs::create_directories(tmp_.path() / "capture");
  }
  ProcessResult render(const std::vector<std::string>& args) {
    std::vector<std::string> a = {"render"};
    a.insert(a.end(), args.begin(), args.end());
    a.push_back("--quiet");
    return run_pba(a, tmp_.path() / "capture");
  }
  void expect_nothing_new() {
    EXPECT_EQ(e2e::join(e2e::list_dir(out_)), "regular") << "files left in " << out_;
  }
  TempDir tmp_;
  fs::path out_;
};

TEST_F(OutputError, UnwritableVideoDirectory) {
  const std::string proc = "/proc/pba-e2e-no-such-dir/y.mp4";
  ProcessResult r = render({kSphere, "-o", proc});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(proc), std::string::npos) << describe(r);
  EXPECT_FALSE(fs::exists(proc));

  const std::string under_file = (out_ / "regular" / "y.mp4").string();
  r = render({kSphere, "-o", under_file});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(under_file), std::string::npos) << describe(r);
  expect_nothing_new();
}

TEST_F(OutputError, UnwritablePngDirectory) {
  const std::string under_file = (out_ / "regular" / "png").string();
  const ProcessResult r = render({kSphere, "--png-dir", under_file});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(under_file), std::string::npos) << describe(r);
  expect_nothing_new();
}

TEST_F(OutputError, OddSizeWithH264) {
  // In the job: the parser rejects it (validate and render alike).
  std::string text = e2e::read_text(kSphere);
  text = std::regex_replace(text, std::regex("width = 160"), "width = 161");
  ASSERT_NE(text.find("width = 161"), std::string::npos);
  const std::string odd = tmp_.file("odd.toml");
  e2e::write_text(odd, text);
  e2e::write_text(tmp_.file("odd_video.toml"), text + "[output]\nvideo = \"x.mp4\"\n");
  ProcessResult r = run_pba({"validate", tmp_.file("odd_video.toml")}, tmp_.path() / "capture");
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("even"), std::string::npos) << describe(r);

  // Only on the command line: the encoder rejects it before writing anything.
  r = render({odd, "-o", (out_ / "odd.mp4").string()});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("even"), std::string::npos) << describe(r);
  expect_nothing_new();
}

TEST_F(OutputError, BadCodec) {
  const std::string job = tmp_.file("vp9.toml");
  e2e::write_text(job, e2e::read_text(kSphere) + "[output]\ncodec = \"vp9\"\n");
  ProcessResult r = render({job, "-o", (out_ / "x.mp4").string()});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("codec"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("vp9"), std::string::npos) << describe(r);
  // A container that does not fit the codec (h264 needs .mp4).
  const std::string mkv = (out_ / "x.mkv").string();
  r = render({kSphere, "-o", mkv});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(".mp4"), std::string::npos) << describe(r);
  expect_nothing_new();
}

TEST(Cli, Compare) {
  TempDir tmp;
  Image a(64, 48), near(64, 48), far(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = a.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(4 * x);
      p[1] = static_cast<std::uint8_t>(5 * y);
      p[2] = 128;
      p[3] = 255;
      std::copy(p, p + 4, near.pixel(x, y));
      near.pixel(x, y)[2] = 129;  // |delta| = 1 everywhere: within the default tolerance
      std::copy(p, p + 4, far.pixel(x, y));
      if (x < 32) far.pixel(x, y)[0] = static_cast<std::uint8_t>(255 - p[0]);
    }
  write_png(tmp.file("a.png"), a);
  write_png(tmp.file("a_copy.png"), a);
  write_png(tmp.file("near.png"), near);
  write_png(tmp.file("far.png"), far);

  ProcessResult r = run_pba({"compare", tmp.file("a.png"), tmp.file("a_copy.png")}, tmp.path());
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("within tolerance"), std::string::npos) << r.out;

  r = run_pba({"compare", tmp.file("a.png"), tmp.file("near.png")}, tmp.path());
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  r = run_pba({"compare", tmp.file("a.png"), tmp.file("near.png"), "--threshold", "0",
               "--max-fraction", "0"},
              tmp.path());
  EXPECT_EQ(r.exit_code, 1) << "options must tighten the tolerance\n" << describe(r);

  const std::string diff = tmp.file("diff.png");
  r = run_pba({"compare", tmp.file("a.png"), tmp.file("far.png"), "--diff", diff}, tmp.path());
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.out.find("OUTSIDE tolerance"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(diff));
  const Image d = read_png(diff);
  EXPECT_EQ(d.width, 64);
  EXPECT_EQ(d.height, 48);

  const std::string missing = tmp.file("missing.png");
  r = run_pba({"compare", tmp.file("a.png"), missing}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find(missing), std::string::npos) << describe(r);
}

TEST(Cli, UnknownSubcommandAndNoSubcommand) {
  TempDir tmp;
  ProcessResult r = run_pba({"frobnicate"}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_FALSE(r.err.empty());
  r = run_pba({}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  r = run_pba({"render", kSphere, "--no-such-option"}, tmp.path());
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  r = run_pba({"--help"}, tmp.path());
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("render"), std::string::npos) << r.out;
}

TEST(Cli, InfoNamesRendererAndEncoders) {
  TempDir tmp;
  const ProcessResult r = run_pba({"info"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("llvmpipe"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("h264"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ffv1"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pba
