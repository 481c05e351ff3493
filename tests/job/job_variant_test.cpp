// A variant's job file (job/job_variant.h) read from another folder is the job with its
// overrides: the same keys and values, the mesh found by an absolute path.
#include "job/job_variant.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "job/job_parser.h"
#include "tests/test_paths.h"
#include "util/error.h"

namespace pba {
namespace {

namespace fs = std::filesystem;

const std::string kJobs = std::string(PBA_SOURCE_DIR) + "/tests/jobs/good/";

TEST(JobVariant, ReadsBackAsTheJobWithItsOverrides) {
  for (const char* name : {"minimal.toml", "mesh_tetra.toml", "bunny_drop.toml"}) {
    const std::vector<Override> o = {parse_set_option("object[0].material.young=123456.5"),
                                     parse_set_option("simulation.seed=3")};
    const JobSpec direct = load_job(kJobs + name, o);
    const std::string text = variant_job_text(kJobs + name, o);
    const JobSpec variant = parse_job(text, "/nowhere/else/job.toml");
    std::map<std::string, std::string> a = direct.keys, b = variant.keys;
    for (auto* m : {&a, &b})
      for (auto& [k, v] : *m)
        if (k.ends_with(".mesh")) v = "(mesh)";
    EXPECT_EQ(a, b) << name;
    ASSERT_EQ(direct.objects.size(), variant.objects.size());
    for (std::size_t i = 0; i < direct.objects.size(); ++i)
      EXPECT_EQ(direct.objects[i].mesh, variant.objects[i].mesh) << name;  // the same file
    EXPECT_EQ(variant.keys.at("object[0].material.young"), "123456.5");
  }
}

TEST(JobVariant, BadOverrideIsInputError) {
  EXPECT_THROW(variant_job_text(kJobs + "minimal.toml", {parse_set_option("object[5].x=1")}),
               InputError);
  EXPECT_THROW(variant_job_text(kJobs + "missing.toml", {}), InputError);
}

}  // namespace
}  // namespace pba
