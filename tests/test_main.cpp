// Test entry point. ctest runs two tests at a time (scripts/test), so each test process uses
// one OpenMP thread and one llvmpipe thread unless it sets counts itself: oversubscribed
// OpenMP barriers spin and made the suite tens of times slower. Results do not depend on it.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdlib>

int main(int argc, char** argv) {
  if (!std::getenv("OMP_NUM_THREADS")) omp_set_num_threads(1);
  setenv("LP_NUM_THREADS", "1", 0);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
