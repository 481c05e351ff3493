// A NaN injected into a running simulation (PBA_TEST_INJECT_NAN, tools/fault_injection.h)
// is caught by the per-substep watchdog: exit code 1, the message names the frame, the phyxel
// and the quantity, and no output is left.
#include <gtest/gtest.h>

#include <string>

#include "../pipeline/e2e_util.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::ProcessResult;
using e2e::TempDir;
namespace fs = std::filesystem;

const std::string kSphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

TEST(NumericalFault, NanVelocityDuringRenderNamesFramePhyxelAndQuantity) {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  const ProcessResult r =
      e2e::run_pba({"render", kSphere, "-o", (out / "v.mp4").string(), "--quiet"}, tmp.path(),
                   {{"PBA_TEST_INJECT_NAN", "3:17"}});
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find("frame 3: simulation became unstable"), std::string::npos) << describe(r);
  // The NaN velocity moves the position in the same substep: both are named.
  EXPECT_NE(r.err.find("phyxel 17 of object 'ball' has a non-finite position and velocity"),
            std::string::npos)
      << describe(r);
  EXPECT_EQ(e2e::join(e2e::list_dir(out)), "") << "no video and no temporary file may stay";
}

TEST(NumericalFault, NanPositionDuringSimulateNamesFramePhyxelAndQuantity) {
  TempDir tmp;
  const fs::path ply = tmp.path() / "ply";
  const ProcessResult r =
      e2e::run_pba({"simulate", kSphere, "--export", ply.string(), "--quiet", "--threads", "1"},
                   tmp.path(), {{"PBA_TEST_INJECT_NAN", "2:0:position"}});
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_NE(r.err.find("frame 2: simulation became unstable"), std::string::npos) << describe(r);
  EXPECT_NE(r.err.find("phyxel 0 of object 'ball' has a non-finite position"), std::string::npos)
      << describe(r);
  // Frames 0 and 1 were complete and stay; frame 2 never appears.
  EXPECT_EQ(e2e::join(e2e::list_dir(ply)), "phyxels_00000.ply phyxels_00001.ply");
}

TEST(NumericalFault, MalformedInjectionIsAnInputError) {
  TempDir tmp;
  const ProcessResult r = e2e::run_pba({"simulate", kSphere, "--quiet", "--threads", "1"},
                                       tmp.path(), {{"PBA_TEST_INJECT_NAN", "3:x"}});
  EXPECT_EQ(r.exit_code, 2) << describe(r);
  EXPECT_NE(r.err.find("PBA_TEST_INJECT_NAN"), std::string::npos) << describe(r);
}

}  // namespace
}  // namespace pba
