// The implicit surface of a thin sheet (the wax puddle, two phyxels thick) next to a few
// sparse phyxels (the remnant of a thin ear, whose neighbours were far at rest): phi must stay
// negative between the sheet's two layers. With a kernel of many spacings, the sparse phyxels
// pulled x-bar sideways across the sheet and phi rose to 0 there: a slot through the puddle,
// rendered as a dark crease at the foot of the last bump (wax_bunny, frames 70 on).
#include <gtest/gtest.h>

#include "surface/multi_surface.h"
#include "surface_test_util.h"

namespace pba {
namespace {

constexpr double kSpacing = 0.02, kHalf = 0.2, kThickness = 0.04;

class SurfaceKernel : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = test::scene_from(
        "[[object]]\nshape = \"box\"\nsize = [0.4, 0.04, 0.4]\nposition = [0.0, 0.02, 0.0]\n"
        "phyxel_spacing = 0.02\ncolor = [0.9, 0.85, 0.7]\n");
    sim_ = std::make_unique<Simulator>(scene_.sim);
    Phyxels& p = sim_->mutable_phyxels();
    // Four phyxels of one corner become sparse (mean spacing four times the sheet's, as at the
    // tip of a thin ear) and are moved to a small heap above the middle of the sheet.
    std::vector<std::size_t> corner(p.size());
    std::iota(corner.begin(), corner.end(), 0);
    std::sort(corner.begin(), corner.end(), [&](std::size_t a, std::size_t b) {
      return p.rest[a].x() + p.rest[a].z() < p.rest[b].x() + p.rest[b].z() ||
             (p.rest[a].x() + p.rest[a].z() == p.rest[b].x() + p.rest[b].z() && a < b);
    });
    corner.resize(4);
    for (std::size_t i : corner) p.mean_spacing[i] *= 4;
    surface_ = std::make_unique<MultiSurface>(sim_->phyxels(), sim_->body_begin(), scene_.surfels,
                                              std::vector<std::uint8_t>{1});
    const Vec3 heap[4] = {
        {0.0, 0.10, 0.0}, {0.0, 0.09, 0.03}, {0.02, 0.075, -0.02}, {-0.02, 0.06, 0.0}};
    for (int k = 0; k < 4; ++k) p.position[corner[k]] = heap[k];
    surface_->update(sim_->phyxels(), sim_->deformation_gradients());
  }
  Scene scene_;
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<MultiSurface> surface_;
};

TEST_F(SurfaceKernel, ThinSheetStaysClosedNextToSparsePhyxels) {
  const ImplicitSurface& field = surface_->field();
  // Between the sheet's two layers phi is about minus the surface radius (a quarter of the
  // thickness and more) everywhere: along the mid-plane through the heap, and far from it.
  double highest = -INFINITY;
  Vec3 at = Vec3::Zero();
  for (int k = -30; k <= 30; ++k) {
    const double x = 0.75 * kHalf * k / 30.0;
    for (double z : {-0.02, 0.0, 0.02, 0.5 * kHalf}) {
      const Vec3 q(x, 0.5 * kThickness, z);
      const FieldSample f = field.evaluate(q);
      ASSERT_TRUE(f.defined);
      if (f.value > highest) highest = f.value, at = q;
    }
  }
  EXPECT_LT(highest, -0.25 * kSpacing)
      << "phi " << highest << " m at " << at.transpose() << " inside the sheet";
}

}  // namespace
}  // namespace pba
