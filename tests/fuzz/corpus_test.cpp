// Every file of the fuzz corpus (tests/fuzz/corpus/{job,obj,ply}: seeds and the regression
// inputs of crashes the fuzzers found) goes through the same code as the fuzzers and must end
// in a clean result or a clean InputError: any other exception fails the test, a crash or a
// sanitizer report (scripts/check-sanitizers) fails the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.h"
#include "tests/test_paths.h"

namespace pba::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> corpus(const std::string& name) {
  std::vector<fs::path> files;
  for (const auto& e :
       fs::directory_iterator(fs::path(PBA_SOURCE_DIR) / "tests/fuzz/corpus" / name))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Runs `run` on every file of the corpus; returns how many were accepted.
template <typename Run>
int run_corpus(const std::string& name, Run run, std::size_t* files) {
  const std::vector<fs::path> paths = corpus(name);
  *files = paths.size();
  int accepted = 0;
  for (const fs::path& p : paths) {
    const std::string bytes = read_bytes(p);
    const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
    try {
      accepted += run(data, bytes.size()) == Outcome::kAccepted;
    } catch (const std::exception& e) {
      ADD_FAILURE() << p << ": not a clean InputError: " << e.what();
    }
  }
  return accepted;
}

TEST(FuzzCorpus, JobFilesParseOrFailCleanly) {
  std::size_t files = 0;
  const int accepted = run_corpus("job", run_job_parser, &files);
  EXPECT_GE(files, 70u);
  // Some seeds are valid jobs: the corpus must reach past the first error.
  EXPECT_GE(accepted, 3);
}

TEST(FuzzCorpus, ObjMeshesLoadOrFailCleanly) {
  std::size_t files = 0;
  const int accepted = run_corpus(
      "obj", [](const std::uint8_t* d, std::size_t n) { return run_mesh_loader(d, n, ".obj"); },
      &files);
  EXPECT_GE(files, 10u);
  EXPECT_GE(accepted, 3);
}

TEST(FuzzCorpus, PlyMeshesLoadOrFailCleanly) {
  std::size_t files = 0;
  const int accepted = run_corpus(
      "ply", [](const std::uint8_t* d, std::size_t n) { return run_mesh_loader(d, n, ".ply"); },
      &files);
  EXPECT_GE(files, 5u);
  EXPECT_GE(accepted, 3);
}

}  // namespace
}  // namespace pba::fuzz
