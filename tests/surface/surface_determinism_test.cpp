// The multi surface gives bit-identical surfels for any thread count (docs/design.md, Determinism),
// through splitting (heavy resampling).
#include <gtest/gtest.h>
#include <omp.h>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

Surfels split_surfels(int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  const Scene scene = test::scene_from(test::sphere_object(0.1, "[0.0, 0.0, 0.0]", 0.02));
  Simulator sim(scene.sim);
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels, {1});
  for (int k = 1; k <= 4; ++k) {
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i)
      p.position[i] = p.rest[i] + Vec3((p.rest[i].x() > 0 ? 0.015 : -0.015) * k, 0, 0);
    surface.update(sim.phyxels(), sim.deformation_gradients());
  }
  omp_set_num_threads(before);
  return surface.surfels();
}

TEST(SurfaceDeterminism, SameSurfelsForOneAndThreeThreads) {
  const Surfels a = split_surfels(1), b = split_surfels(3);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.center[i], b.center[i]) << i;
    ASSERT_EQ(a.axis_u[i], b.axis_u[i]) << i;
    ASSERT_EQ(a.axis_v[i], b.axis_v[i]) << i;
    ASSERT_EQ(a.color[i], b.color[i]) << i;
  }
}

}  // namespace
}  // namespace pba
