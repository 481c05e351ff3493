// --vary parsing, the combinations and their names (app/sweep_plan.h), and how a clip is cut
// into pieces (app/pieces.h).
#include "app/sweep_plan.h"

#include <gtest/gtest.h>

#include "app/pieces.h"
#include "app/thread_plan.h"
#include "util/error.h"

namespace pba {
namespace {

TEST(SweepPlan, ValuesSplitAtTopLevelCommasOnly) {
  const Vary v = parse_vary("camera.position=[0, 1, 3],[1,2,3],\"a,b\",4");
  EXPECT_EQ(v.key, "camera.position");
  EXPECT_EQ(v.values, (std::vector<std::string>{"[0, 1, 3]", "[1,2,3]", "\"a,b\"", "4"}));
}

TEST(SweepPlan, BadSyntaxNamesTheOption) {
  for (const char* bad : {"young", "=1,2", "a.b=1,,2", "a.b=", "a.b=[1,2", "a.b=1]", "a.b=\"x"}) {
    try {
      parse_vary(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--vary ") + bad), std::string::npos)
          << e.what();
    }
  }
}

TEST(SweepPlan, EveryCombinationFirstVaryingSlowest) {
  const auto v = expand_variants(
      {parse_vary("object[0].material.young=1e5,2e5"), parse_vary("simulation.cfl=0.5,0.25,0.1")});
  ASSERT_EQ(v.size(), 6u);
  EXPECT_EQ(v[0].name, "object0.material.young=1e5,simulation.cfl=0.5");
  EXPECT_EQ(v[2].name, "object0.material.young=1e5,simulation.cfl=0.1");
  EXPECT_EQ(v[3].name, "object0.material.young=2e5,simulation.cfl=0.5");
  ASSERT_EQ(v[4].overrides.size(), 2u);
  EXPECT_EQ(v[4].overrides[0].key, "object[0].material.young");
  EXPECT_EQ(v[4].overrides[0].value, "2e5");
  EXPECT_EQ(v[4].overrides[1].value, "0.25");
  EXPECT_EQ(v[4].overrides[1].source, "--vary simulation.cfl=0.25");
}

TEST(SweepPlan, NamesAreSafeFileNames) {
  EXPECT_EQ(name_part("camera.position", "[0, 1, 3]"), "camera.position=0_1_3");
  EXPECT_EQ(name_part("output.video", "\"a/../b c\""), "output.video=a_.._b_c");
  const auto v = expand_variants({parse_vary("simulation.seed=" + std::string(300, '1'))});
  EXPECT_LE(v[0].name.size(), 160u);
  EXPECT_EQ(v[0].name.find('/'), std::string::npos);
}

TEST(SweepPlan, RefusesTwiceTheSameKeyAndCollidingNames) {
  EXPECT_THROW(expand_variants({parse_vary("a.b=1"), parse_vary("a.b=2")}), InputError);
  // "x y" and "x?y" are different values but the same file name.
  EXPECT_THROW(expand_variants({parse_vary("a.b=\"x y\",\"x?y\"")}), InputError);
  EXPECT_THROW(expand_variants({}), InputError);
}

TEST(SweepPlan, PoolSplitsTheCores) {
  EXPECT_EQ(pool_threads(2, 2), 1);
  EXPECT_EQ(pool_threads(4, 2), 1);
  EXPECT_EQ(pool_threads(3, 16), 5);
  EXPECT_EQ(pool_threads(1, 8), 8);
}

TEST(Pieces, RangesCoverEveryFrameOnce) {
  const auto r = piece_ranges(31, 4);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r.front().first, 0);
  EXPECT_EQ(r.back().second, 31);
  for (std::size_t i = 1; i < r.size(); ++i) EXPECT_EQ(r[i].first, r[i - 1].second);
  for (const auto& [a, b] : r) EXPECT_GE(b - a, 7);
  EXPECT_THROW(piece_ranges(3, 4), InputError);
  EXPECT_THROW(piece_ranges(3, 0), InputError);
}

}  // namespace
}  // namespace pba
