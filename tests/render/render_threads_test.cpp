// The image does not depend on llvmpipe's thread count (tiles are rasterized in primitive
// order): one frame of the sphere_drop golden job renders byte-identical PNGs with
// LP_NUM_THREADS = 1, 2 and 4 and unset (the renderer's default) in the child's environment.
#include <gtest/gtest.h>

#include <string>

#include "../pipeline/e2e_util.h"

namespace pba {
namespace {

TEST(RenderThreads, LlvmpipeThreadCountsGiveIdenticalPngs) {
  e2e::TempDir tmp;
  const std::string job = e2e::source_dir() + "/tests/golden/sphere_drop.toml";
  std::string first;
  for (const std::string lp : {"1", "2", "4", ""}) {
    const std::string dir = "lp" + lp;
    const e2e::ProcessResult r = e2e::run_pba(
        {"render", job, "--png-dir", tmp.file(dir), "--frames", "0:1", "--threads", "1", "--quiet"},
        tmp.path(), {{"LP_NUM_THREADS", lp}});
    ASSERT_EQ(r.exit_code, 0) << e2e::describe(r);
    const auto pngs = e2e::list_dir(tmp.path() / dir);
    ASSERT_EQ(pngs.size(), 1u) << e2e::join(pngs);
    const std::string png = e2e::read_text(tmp.file(dir + "/" + pngs[0]));
    ASSERT_FALSE(png.empty());
    if (first.empty())
      first = png;
    else
      EXPECT_TRUE(png == first) << "LP_NUM_THREADS=" << (lp.empty() ? "(unset)" : lp)
                                << " differs from LP_NUM_THREADS=1";
  }
}

}  // namespace
}  // namespace pba
