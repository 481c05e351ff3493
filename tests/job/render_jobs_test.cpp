// The example jobs of render_jobs/ must keep up with the job format: each one parses and
// passes validation (a renamed or retyped key would otherwise surface only when a user runs it).
#include <gtest/gtest.h>

#include <filesystem>

#include "../pipeline/e2e_util.h"
#include "job/job_parser.h"

namespace pba {
namespace {

namespace fs = std::filesystem;

TEST(RenderJobs, EveryExampleJobParses) {
  const fs::path dir = fs::path(e2e::source_dir()) / "render_jobs";
  std::size_t jobs = 0;
  for (const std::string& name : e2e::list_dir(dir)) {
    if (fs::path(name).extension() != ".toml") continue;
    ++jobs;
    const std::string path = (dir / name).string();
    try {
      const JobSpec job = load_job(path);
      EXPECT_FALSE(job.objects.empty()) << path;
    } catch (const std::exception& e) {
      ADD_FAILURE() << path << ": " << e.what();
    }
  }
  EXPECT_GE(jobs, 9u) << "render_jobs/ lost its examples";
}

}  // namespace
}  // namespace pba
