#include "app/thread_plan.h"

#include <omp.h>

#include <algorithm>
#include <cstdlib>

namespace pba {

ThreadPlan plan_threads(int requested, ThreadUse use, int cores, const char* lp_env) {
  cores = std::max(1, cores);
  ThreadPlan plan;
  const int lp = lp_env ? std::atoi(lp_env) : 0;
  plan.raster = lp > 0 ? lp : use == ThreadUse::SimAndRender ? std::max(1, cores / 4) : 4;
  if (requested > 0)
    plan.sim = requested;
  else if (use == ThreadUse::SmallBodies)
    plan.sim = 1;
  else if (use == ThreadUse::SimAndRender)
    plan.sim = std::max(1, cores - plan.raster);
  else
    plan.sim = cores;
  return plan;
}

int pool_threads(int jobs, int cores) {
  return std::max(1, std::max(1, cores) / std::max(1, jobs));
}

void apply_thread_plan(const ThreadPlan& plan) {
  setenv("LP_NUM_THREADS", std::to_string(plan.raster).c_str(), 1);
  omp_set_num_threads(plan.sim);
}

}  // namespace pba
