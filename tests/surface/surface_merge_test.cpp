// Two blobs pushed into each other by hand (phyxels moved directly): the surfels that the
// displacement field carries into the other blob are removed, and the merged body stays
// closed. "Inside" is measured against the known union of the two balls.
#include <gtest/gtest.h>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

constexpr double kRadius = 0.08, kSpacing = 0.02, kStart = 0.12, kEnd = 0.05;

double union_distance(const Vec3& q) {  // signed: negative inside the union of the balls
  return std::min((q - Vec3(-kEnd, 0, 0)).norm(), (q - Vec3(kEnd, 0, 0)).norm()) - kRadius;
}

class SurfaceMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::scene_from(
        test::sphere_object(kRadius, "[-0.12, 0.0, 0.0]", kSpacing) +
        test::sphere_object(kRadius, "[0.12, 0.0, 0.0]", kSpacing, "[0.2, 0.4, 0.8]"));
    sim_ = std::make_unique<Simulator>(scene_.sim);
    surface_ = std::make_unique<MultiSurface>(sim_->phyxels(), sim_->body_begin(), scene_.surfels,
                                              std::vector<std::uint8_t>{1, 1});
    initial_ = surface_->surfels().size();
    for (int k = 1; k <= 6; ++k) {
      const double c = kStart + (kEnd - kStart) * k / 6.0;
      Phyxels& p = sim_->mutable_phyxels();
      for (std::size_t i = 0; i < p.size(); ++i)
        p.position[i] = p.rest[i] + Vec3(p.body[i] == 0 ? kStart - c : c - kStart, 0, 0);
      surface_->update(sim_->phyxels(), sim_->deformation_gradients());
    }
  }
  Scene scene_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<MultiSurface> surface_;
  std::size_t initial_ = 0;
};

TEST_F(SurfaceMerge, NoSurfelsRemainInsideTheMergedBody) {
  const Surfels& s = surface_->surfels();
  std::size_t inside = 0;
  double deepest = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double d = union_distance(s.center[i]);
    deepest = std::min(deepest, d);
    inside += d < -kSpacing;
  }
  EXPECT_EQ(inside, 0u) << "deepest surfel " << -deepest << " m inside";
  EXPECT_LT(s.size(), initial_);  // the caps inside the other blob are gone
  int count = 0;
  test::components(s.center, 3 * surface_->spacing(0), &count);
  EXPECT_EQ(count, 1);
}

TEST_F(SurfaceMerge, MergedBodyIsClosedFromAnyAngle) {
  SplatRenderer renderer(test::small_render());
  const SplatFrame frame = test::splats(surface_->surfels());
  test::debug_png("merge_oblique", frame, {0.5f, 0.4f, 0.5f});
  for (const glm::vec3& eye :
       std::vector<glm::vec3>{{0, 0, 0.8}, {0.5, 0.4, 0.5}, {-0.3, -0.6, 0.4}}) {
    const test::SilhouetteCount c = test::silhouette_holes(
        renderer, frame, eye,
        [](const glm::dvec3& q) { return union_distance(Vec3(q.x, q.y, q.z)) < -kSpacing; });
    EXPECT_GT(c.inside, 300);
    EXPECT_EQ(c.holes, 0) << "eye " << eye.x << " " << eye.y << " " << eye.z;
  }
}

}  // namespace
}  // namespace pba

namespace pba {
namespace {

// Without the removal of surfels carried inside (and without blending), the caps stay inside
// the other blob: the check above can fail.
TEST(SurfaceMergeControl, DisplacementAloneLeavesSurfelsInside) {
  const Scene scene = test::scene_from(
      test::sphere_object(kRadius, "[-0.12, 0.0, 0.0]", kSpacing) +
      test::sphere_object(kRadius, "[0.12, 0.0, 0.0]", kSpacing, "[0.2, 0.4, 0.8]"));
  Simulator sim(scene.sim);
  MultiSurfaceSettings off;
  off.inside_fraction = 1e9, off.other_depth = 0;
  off.change_low = 10, off.change_high = 11, off.distance_low = 10, off.distance_high = 11;
  MultiSurface surface(sim.phyxels(), sim.body_begin(), scene.surfels, {1, 1}, off);
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i)
    p.position[i] = p.rest[i] + Vec3(p.body[i] == 0 ? kStart - kEnd : kEnd - kStart, 0, 0);
  surface.update(sim.phyxels(), sim.deformation_gradients());
  std::size_t inside = 0;
  for (const Vec3& x : surface.surfels().center) inside += union_distance(x) < -kSpacing;
  EXPECT_GT(inside, 100u);
}

}  // namespace
}  // namespace pba
