// Reference update (sim/reference_update.h): a rebase keeps the elastic state (a stretched and
// rotated body still springs back to its rest shape), keeps masses, lets a plastic body deform
// beyond its plastic bound while keeping its volume, and leaves an undeformed body as it was.
#include "sim/reference_update.h"

#include <gtest/gtest.h>

#include "sim/continuum.h"
#include "sim/deterministic_sum.h"
#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

constexpr double kSpacing = 0.01;

BodySetup bar(int nx, double damping) {
  BodySetup b = test::lattice_box(nx, 3, 3, kSpacing, 0.1, 5);
  b.material.young = 2e4;
  b.material.damping = damping;
  return b;
}

double total_mass(const Phyxels& p) {
  return deterministic_sum<double>(p.size(), [&](std::size_t i) { return p.mass[i]; });
}
// Deformed volume relative to the original rest state: sum_i v_i det F_i.
double deformed_volume(const Simulator& sim) {
  const std::vector<Mat3> f = sim.deformation_gradients();
  const Phyxels& p = sim.phyxels();
  return deterministic_sum<double>(p.size(),
                                   [&](std::size_t i) { return p.volume[i] * f[i].determinant(); });
}

TEST(ReferenceUpdate, RebasingAnUndeformedBodyChangesNothing) {
  BodySetup b = bar(8, 0.0);
  Simulator sim(test::single_body(b));
  const Neighborhoods before = sim.neighborhoods();
  const std::vector<double> volume = sim.phyxels().volume;
  sim.rebase_bodies({1});
  EXPECT_EQ(sim.neighborhoods().index, before.index);
  EXPECT_EQ(sim.neighborhoods().reverse_source, before.reverse_source);
  EXPECT_EQ(sim.phyxels().volume, volume);
  sim.advance_to(0.01);
  double moved = 0;
  for (std::size_t i = 0; i < sim.phyxels().size(); ++i)
    moved = std::max(moved, (sim.phyxels().position[i] - b.rest[i]).norm());
  EXPECT_LT(moved, 1e-12);
  ASSERT_NE(sim.reference_update(), nullptr);
  EXPECT_EQ(sim.reference_update()->rebases(), 1u);
}

// Stretch by 8 % along x, rotate by 30 degrees about z, rebase, release: the elastic strain was
// carried into the new frame (rotated), so the bar springs back to its rest length along its
// rotated axis. Without the carried strain it would stay stretched; without the rotation it
// would relax along the wrong axes.
TEST(ReferenceUpdate, RebaseCarriesTheElasticStrainAndItsRotation) {
  BodySetup b = bar(10, 0.005);
  Simulator sim(test::single_body(b));
  Phyxels& p = sim.mutable_phyxels();
  const double angle = 30.0 * M_PI / 180.0;
  const Mat3 r = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 f = r * Vec3(1.08, 1.0, 1.0).asDiagonal().toDenseMatrix();
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = f * p.rest[i];
  const double mass = total_mass(p);
  sim.rebase_bodies({1});
  EXPECT_EQ(total_mass(sim.phyxels()), mass);
  sim.advance_to(0.3);
  const Vec3 axis = r.col(0), side = r.col(1);
  double lo = INFINITY, hi = -INFINITY, wlo = INFINITY, whi = -INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.position[i].dot(axis)), hi = std::max(hi, p.position[i].dot(axis));
    wlo = std::min(wlo, p.position[i].dot(side)), whi = std::max(whi, p.position[i].dot(side));
  }
  double rlo = INFINITY, rhi = -INFINITY, rwlo = INFINITY, rwhi = -INFINITY;
  for (const Vec3& x : b.rest) {
    rlo = std::min(rlo, x.x()), rhi = std::max(rhi, x.x());
    rwlo = std::min(rwlo, x.y()), rwhi = std::max(rwhi, x.y());
  }
  EXPECT_NEAR((hi - lo) / (rhi - rlo), 1.0, 0.01);  // 8 % stretch undone to within 1 %
  EXPECT_NEAR((whi - wlo) / (rwhi - rwlo), 1.0, 0.02);
}

// A plastic bar with max = 0.04 stretched hard: without flow the permanent set is bounded by
// max; with flow = 0.02 the body is rebased as it yields and ends longer than max allows.
// Mass is unchanged and the settled volume is within 2 % of the initial one (deviatoric flow).
TEST(ReferenceUpdate, FlowingBarDeformsBeyondMaxAndKeepsMassAndVolume) {
  auto run = [](double flow, double* volume_error, std::size_t* rebases) {
    BodySetup b = bar(10, 0.005);
    b.material.plasticity = {0.005, 60.0, 0.04, flow};
    const double half = 0.05;
    for (const Vec3& x : b.rest) b.velocity.emplace_back(2.0 * (x.x() - half) / half, 0, 0);
    Simulator sim(test::single_body(b));
    const double mass = total_mass(sim.phyxels());
    const double v0 = deformed_volume(sim);
    double worst = 0;
    for (int k = 1; k <= 30; ++k) {
      sim.advance_to(0.01 * k);
      EXPECT_EQ(total_mass(sim.phyxels()), mass);
      worst = std::max(worst, std::abs(deformed_volume(sim) / v0 - 1));
    }
    // Settled: what is left is plastic, and deviatoric flow keeps the volume.
    if (volume_error) *volume_error = std::abs(deformed_volume(sim) / v0 - 1);
    EXPECT_LT(worst, 0.08);  // elastic volume change while it rings (nu = 0.3)
    if (rebases) *rebases = sim.reference_update() ? sim.reference_update()->rebases() : 0;
    std::printf("flow %g: %zu rebases, settled volume error %g, worst %g\n", flow,
                sim.reference_update() ? sim.reference_update()->rebases() : 0,
                std::abs(deformed_volume(sim) / v0 - 1), worst);
    const Phyxels& p = sim.phyxels();
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& x : p.position) lo = std::min(lo, x.x()), hi = std::max(hi, x.x());
    return (hi - lo) / (10 * kSpacing);
  };
  const double bounded = run(0.0, nullptr, nullptr);
  double volume_error = 0;
  std::size_t rebases = 0;
  const double flowing = run(0.02, &volume_error, &rebases);
  EXPECT_GT(rebases, 0u);
  EXPECT_GT(flowing, bounded + 0.03) << "bounded " << bounded << " flowing " << flowing;
  EXPECT_LT(volume_error, 0.02);
}

}  // namespace
}  // namespace pba
