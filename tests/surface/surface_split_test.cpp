// A sphere pulled apart into two half-spheres by hand (phyxels moved directly, no physics):
// the multi-representation surface becomes two closed surfel sets. Each is rendered from
// several angles; no background pixel may show inside the silhouette of either half (the
// known half-balls, eroded by one phyxel spacing: the phyxels sample the solid to within that).
#include <gtest/gtest.h>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

constexpr double kRadius = 0.1, kSpacing = 0.02, kPull = 0.06;  // each half moves kPull

// Pulls the halves x < 0 and x > 0 apart by `offset` each and updates the surface.
void pull(Simulator& sim, MultiSurface& surface, double offset) {
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i)
    p.position[i] = p.rest[i] + Vec3((p.rest[i].x() > 0 ? 1 : -1) * offset, 0, 0);
  surface.update(sim.phyxels(), sim.deformation_gradients());
}

bool in_half_ball(const glm::dvec3& q, int side, double margin) {
  const glm::dvec3 c(side * kPull, 0, 0);
  return glm::length(q - c) < kRadius - margin && side * (q.x - c.x) > margin;
}

class SurfaceSplit : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::scene_from(test::sphere_object(kRadius, "[0.0, 0.0, 0.0]", kSpacing));
    sim_ = std::make_unique<Simulator>(scene_.sim);
    surface_ = std::make_unique<MultiSurface>(sim_->phyxels(), sim_->body_begin(), scene_.surfels,
                                              std::vector<std::uint8_t>{1});
    for (int k = 1; k <= 6; ++k) pull(*sim_, *surface_, kPull * k / 6.0);
  }
  Scene scene_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<MultiSurface> surface_;
};

TEST_F(SurfaceSplit, GivesTwoSurfelSetsOneOnEachHalf) {
  const Surfels& s = surface_->surfels();
  int count = 0;
  const std::vector<int> label = test::components(s.center, 3 * surface_->spacing(0), &count);
  EXPECT_EQ(count, 2);
  // Each set lies on one side only.
  std::vector<int> side_of(count, 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int side = s.center[i].x() > 0 ? 1 : -1;
    if (side_of[label[i]] == 0) side_of[label[i]] = side;
    EXPECT_EQ(side_of[label[i]], side) << "surfel " << i << " at x = " << s.center[i].x();
  }
  // Every surfel lies near one of the two halves (within two phyxel spacings of its shell).
  for (std::size_t i = 0; i < s.size(); ++i) {
    const glm::dvec3 q(s.center[i].x(), s.center[i].y(), s.center[i].z());
    const int side = q.x > 0 ? 1 : -1;
    EXPECT_FALSE(in_half_ball(q, side, 2 * kSpacing)) << "surfel " << i << " deep inside";
    EXPECT_TRUE(in_half_ball(q, side, -kSpacing))
        << "surfel " << i << " far outside: x - c = " << q.x - side * kPull
        << ", |q - c| = " << glm::length(q - glm::dvec3(side * kPull, 0, 0));
  }
}

TEST_F(SurfaceSplit, SilhouettesHaveNoHolesFromAnyAngle) {
  SplatRenderer renderer(test::small_render());
  const SplatFrame frame = test::splats(surface_->surfels());
  test::debug_png("split_oblique", frame, {0.55f, 0.2f, 0.55f});
  test::debug_png("split_side", frame, {0.0f, 0.0f, 0.6f});
  // Side view, top view, and obliques that look into the gap at both cut faces.
  const std::vector<glm::vec3> eyes = {
      {0, 0, 0.8}, {0, 0.8, 0.01}, {0.55, 0.2, 0.55}, {-0.55, -0.25, 0.5}, {0.3, -0.6, -0.4}};
  for (const glm::vec3& eye : eyes) {
    const test::SilhouetteCount c =
        test::silhouette_holes(renderer, frame, eye, [](const glm::dvec3& q) {
          return in_half_ball(q, 1, kSpacing) || in_half_ball(q, -1, kSpacing);
        });
    EXPECT_GT(c.inside, 300) << "eye " << eye.x << " " << eye.y << " " << eye.z;
    EXPECT_EQ(c.holes, 0) << "eye " << eye.x << " " << eye.y << " " << eye.z << " of " << c.inside;
  }
}

}  // namespace
}  // namespace pba
