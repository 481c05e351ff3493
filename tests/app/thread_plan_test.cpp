// The thread plan: one decision for the simulator and llvmpipe (app/thread_plan.h).
#include "app/thread_plan.h"

#include <gtest/gtest.h>

namespace pba {
namespace {

TEST(ThreadPlan, SplitsTheCoresWhenBothRun) {
  ThreadPlan p = plan_threads(0, ThreadUse::SimAndRender, 16, nullptr);
  EXPECT_EQ(p.raster, 4);
  EXPECT_EQ(p.sim, 12);
  p = plan_threads(0, ThreadUse::SimAndRender, 2, nullptr);
  EXPECT_EQ(p.raster, 1);
  EXPECT_EQ(p.sim, 1);
}

TEST(ThreadPlan, ExplicitValuesWin) {
  ThreadPlan p = plan_threads(3, ThreadUse::SimAndRender, 16, "2");
  EXPECT_EQ(p.sim, 3);
  EXPECT_EQ(p.raster, 2);
  p = plan_threads(0, ThreadUse::SimAndRender, 16, "8");
  EXPECT_EQ(p.sim, 8);
  EXPECT_EQ(plan_threads(5, ThreadUse::SmallBodies, 16, nullptr).sim, 5);
}

TEST(ThreadPlan, DefaultsPerUse) {
  EXPECT_EQ(plan_threads(0, ThreadUse::Simulate, 8, nullptr).sim, 8);
  EXPECT_EQ(plan_threads(0, ThreadUse::SmallBodies, 8, nullptr).sim, 1);
  EXPECT_EQ(plan_threads(0, ThreadUse::RenderOnly, 8, nullptr).raster, 4);
  EXPECT_EQ(plan_threads(0, ThreadUse::RenderOnly, 8, "garbage").raster, 4);
}

}  // namespace
}  // namespace pba
