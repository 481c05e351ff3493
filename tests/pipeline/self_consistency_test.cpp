// Self-consistency (exact): the same job renders byte-identical PNG frames whatever the number
// of simulator threads (--threads) and of llvmpipe threads (LP_NUM_THREADS in the child's
// environment). Runs the binary, so the whole program is covered.
#include <gtest/gtest.h>

#include <string>

#include "e2e_util.h"

namespace pba {
namespace {

using e2e::TempDir;
namespace fs = std::filesystem;

// Renders tests/golden/sphere_drop.toml into `dir` and returns the PNG names.
std::vector<std::string> render_pngs(const TempDir& tmp, const std::string& dir,
                                     const std::string& threads, const std::string& lp_threads) {
  const std::string job = e2e::source_dir() + "/tests/golden/sphere_drop.toml";
  const e2e::ProcessResult r =
      e2e::run_pba({"render", job, "--png-dir", tmp.file(dir), "--threads", threads, "--quiet"},
                   tmp.path(), {{"LP_NUM_THREADS", lp_threads}, {"OMP_NUM_THREADS", ""}});
  EXPECT_EQ(r.exit_code, 0) << e2e::describe(r);
  return e2e::list_dir(tmp.path() / dir);
}

void expect_identical(const TempDir& tmp, const std::string& a, const std::string& b,
                      const std::vector<std::string>& frames) {
  for (const std::string& f : frames) {
    const std::string pa = tmp.file(a + "/" + f), pb = tmp.file(b + "/" + f);
    const std::string da = e2e::read_text(pa), db = e2e::read_text(pb);
    EXPECT_FALSE(da.empty()) << pa;
    EXPECT_TRUE(da == db) << "not byte-identical: " << pa << " vs " << pb;
  }
}

TEST(SelfConsistency, ThreadCountsGiveIdenticalFrames) {
  TempDir tmp;
  const auto t1 = render_pngs(tmp, "omp1_lp2", "1", "2");
  const auto t2 = render_pngs(tmp, "omp2_lp2", "2", "2");
  const auto lp1 = render_pngs(tmp, "omp2_lp1", "2", "1");
  ASSERT_EQ(t1.size(), 5u) << e2e::join(t1);
  ASSERT_EQ(e2e::join(t1), e2e::join(t2));
  ASSERT_EQ(e2e::join(t1), e2e::join(lp1));
  expect_identical(tmp, "omp1_lp2", "omp2_lp2", t1);  // simulator: --threads 1 vs 2
  expect_identical(tmp, "omp2_lp2", "omp2_lp1", t1);  // llvmpipe: LP_NUM_THREADS 2 vs 1
  // The frames differ from each other (the ball moves), so equality above is not vacuous.
  EXPECT_NE(e2e::read_text(tmp.file("omp1_lp2/" + t1.front())),
            e2e::read_text(tmp.file("omp1_lp2/" + t1.back())));
}

}  // namespace
}  // namespace pba
