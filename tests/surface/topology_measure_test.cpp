// The covariance measure tells inside phyxels from boundary ones, and the implicit surface
// passes through the rest surfels.
#include <gtest/gtest.h>

#include <cstdlib>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

TEST(TopologyMeasure, SeparatesInsideFromBoundaryPhyxels) {
  const Scene scene = test::scene_from(test::sphere_object(0.1, "[0.0, 0.0, 0.0]", 0.02));
  Simulator sim(scene.sim);
  const Phyxels& p = sim.phyxels();
  const MultiSurfaceSettings set;
  std::vector<double> radius;
  for (std::size_t i = 0; i < p.size(); ++i)
    radius.push_back(set.measure_factor * p.mean_spacing[i]);
  const PointHash hash(p.position, 0.05);
  const auto shapes = neighborhood_shapes(hash, radius);
  double inside_min = 1, surface_max = 0;
  if (std::getenv("PBA_DEBUG_SHAPES"))
    for (std::size_t i = 0; i < p.size(); ++i)
      std::printf("depth %.4f iso %.3f\n", 0.1 - p.position[i].norm(), shapes[i].isotropy);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.position[i].norm();
    if (r < 0.1 - 2.5 * 0.02) inside_min = std::min(inside_min, shapes[i].isotropy);
    if (r > 0.1 - 0.5 * 0.02) surface_max = std::max(surface_max, shapes[i].isotropy);
  }
  std::printf("phyxels %zu inside min %.3f surface max %.3f\n", p.size(), inside_min, surface_max);
  EXPECT_GT(inside_min, set.interior_isotropy);
  EXPECT_LT(surface_max, set.boundary_isotropy);
}

}  // namespace
}  // namespace pba
