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
// (creep 150/s: rebases are at least 1/creep apart, and the stretch is over in ~50 ms.)
// Mass is unchanged and the settled volume is within 2 % of the initial one (deviatoric flow).
TEST(ReferenceUpdate, FlowingBarDeformsBeyondMaxAndKeepsMassAndVolume) {
  auto run = [](double flow, double* volume_error, std::size_t* rebases) {
    BodySetup b = bar(10, 0.005);
    b.material.plasticity = {0.005, 150.0, 0.04, flow};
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

// A plastic block thrown onto the ground at 4 m/s flows on impact and is rebased again and again
// (flow 0.05, hourglass control on). Each rebase bakes the particle noise of F into the rest
// state; before the fix (carried strain pushed forward with F^-1 without bound, hourglass bonds
// weighted 1/|X|^2, rebases every few substeps) the same run rebased 364 times, omega_max grew
// 34x (so the step shrank 34x) and the carried strain reached 540. Stated bounds: omega_max
// within 2x of the start, no rebase adds elastic energy, rebases at least 1/creep apart.
TEST(ReferenceUpdate, RepeatedFlowKeepsTheStableStepAndNeverAddsElasticEnergy) {
  BodySetup b = test::lattice_box(8, 4, 4, kSpacing, 0.1, 5);
  b.material.young = 2e4;
  b.material.damping = 0.0005;
  b.material.hourglass = 0.1;
  b.material.volume_stiffness = 2e3;
  const double creep = 60.0;
  b.material.plasticity = {0.004, creep, 0.3, 0.05};
  for (Vec3& x : b.rest) x.y() += 0.005;
  for (std::size_t i = 0; i < b.rest.size(); ++i) b.velocity.emplace_back(0, -4.0, 0);
  SimulationSetup s = test::single_body(b, Vec3(0, -9.81, 0));
  s.colliders.push_back(Collider{});  // ground plane y = 0
  Simulator sim(s);
  const double omega0 = sim.omega_max();
  double omega = omega0;
  for (int k = 1; k <= 10; ++k) {
    sim.advance_to(0.02 * k);
    omega = std::max(omega, sim.omega_max());
  }
  ASSERT_NE(sim.reference_update(), nullptr);
  const std::vector<RebaseRecord>& rec = sim.reference_update()->records();
  EXPECT_GE(rec.size(), 5u) << "it was made to flow repeatedly";
  for (std::size_t k = 0; k < rec.size(); ++k) {
    omega = std::max(omega, rec[k].omega_max);
    EXPECT_LE(rec[k].energy_after, rec[k].energy_before * (1 + 1e-12)) << "rebase " << k;
    if (k > 0) {
      EXPECT_GE(rec[k].time - rec[k - 1].time, 1.0 / creep - 1e-12);
    }
  }
  EXPECT_LT(omega, 2.0 * omega0) << "omega_max grew from " << omega0;
}

// A box squeezed to 90 % in every direction and rebased while squeezed keeps its stored
// compression: the volume term's energy is the same just after the rebase (its stress-free
// volume is remembered in rest_jacobian, not reset to the squeezed one), and released, the box
// returns to its original volume within 1 %. (Before, the volume term restarted from the
// squeezed state and only the weak shear/Lame part pushed back.)
TEST(ReferenceUpdate, VolumeTermKeepsItsCompressionThroughARebase) {
  BodySetup b = test::lattice_box(6, 6, 6, kSpacing, 0.1, 3);
  b.material.young = 2e3;
  b.material.volume_stiffness = 1e5;
  b.material.damping = 0.01;
  Simulator sim(test::single_body(b));
  Phyxels& p = sim.mutable_phyxels();
  const Vec3 centre(0.03, 0.03, 0.03);
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = centre + 0.9 * (p.rest[i] - centre);
  const double v0 = deformed_volume(sim);
  const EnergyReport before = sim.energy();
  sim.rebase_bodies({1});
  const EnergyReport after = sim.energy();
  EXPECT_NEAR(after.internal.volume, before.internal.volume, 1e-9 * before.internal.volume);
  EXPECT_LE(after.internal.elastic, before.internal.elastic * (1 + 1e-12));
  // Current volume sum_i v_i det F_i (v_i now the squeezed rest volume) against the original
  // sum_i v_i / J_r,i (J_r = 0.729), averaged over 0.1..0.3 s.
  auto volume = [&] { return deformed_volume(sim); };
  double v_start = 0;
  for (std::size_t i = 0; i < p.size(); ++i) v_start += p.volume[i] / p.rest_jacobian[i];
  double v = 0;
  for (int k = 1; k <= 300; ++k) {
    sim.advance_to(0.001 * k);
    if (k > 100) v += volume() / 200;
  }
  EXPECT_NEAR(v0 / v_start, 0.729, 0.01);  // it was squeezed
  EXPECT_NEAR(v / v_start, 1.0, 0.01);
}

}  // namespace
}  // namespace pba
