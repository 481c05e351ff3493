// The one place that decides how many threads pba uses: OpenMP threads for the simulator and
// llvmpipe rasterizer threads (LP_NUM_THREADS, read once when the first GL context starts).
// main() computes the plan from --threads, the cores and the environment, applies it before
// anything else runs, and passes `sim` down. Results do not depend on either count.
#pragma once

#include <string>

namespace pba {

enum class ThreadUse {
  Simulate,      // simulator only (simulate, validate)
  SimAndRender,  // simulator and rasterizer at the same time (render)
  RenderOnly,    // rasterizer, the simulator not at the same time (figure, render from cache)
  SmallBodies,   // the stress suite: one thread beats two (barriers cost more than the work)
};

struct ThreadPlan {
  int sim = 1;     // OpenMP threads of the simulator
  int raster = 4;  // llvmpipe threads
};

// `requested` = --threads (0 = automatic); `lp_env` = LP_NUM_THREADS or null; `cores` > 0.
// Simulation and rasterisation running at the same time split the cores instead of both taking
// all of them (oversubscribed OpenMP barriers cost a time slice each: the demo ran 1.7x slower
// on 2 cores): llvmpipe a quarter, the simulator the rest. Alone, llvmpipe gets 4 threads
// (more than 2 cores measured faster, docs/performance.md). An explicit value always wins.
ThreadPlan plan_threads(int requested, ThreadUse use, int cores, const char* lp_env);

// OpenMP threads for each of `jobs` pba processes run side by side on `cores` (a sweep's pool):
// the cores split evenly, at least one each. The children plan their own threads from it.
int pool_threads(int jobs, int cores);

// Sets LP_NUM_THREADS and this thread's OpenMP count. Call before any GL context exists.
void apply_thread_plan(const ThreadPlan& plan);

}  // namespace pba
