// Clamp ghosts (sim/clamp_mirror.h): images, exactness for fields that vanish on the clamp
// plane, forces as minus the gradient of the energy with u_ghost = -u(image), determinism; on
// a lattice (images are phyxels) and jittered (images interpolated).
#include "sim/clamp_mirror.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "force_check.h"
#include "sim/internal_forces.h"
#include "sim/simulator.h"
#include "static_cantilever.h"
#include "test_bodies.h"

namespace pba {
namespace {

// A short beam, 3 pinned layers behind x = 0, 7 free ones, 3 x 3 section; `jitter` moves every
// phyxel by up to that fraction of the spacing per axis (the ghosts then interpolate their
// images).
BodySetup small_beam(beam::Clamp clamp, double kv = 0, double hourglass = 0, double jitter = 0) {
  BodySetup b = beam::clamped_beam(7, 3, 3, 0.1, clamp);
  if (jitter > 0) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-jitter * 0.1, jitter * 0.1);
    for (Vec3& x : b.rest) {
      const bool pinned = x.x() < 0;
      x += Vec3(u(rng), u(rng), u(rng));
      if (pinned != (x.x() < 0)) x.x() = -x.x();  // keep each phyxel on its side of the plane
    }
    if (clamp == beam::Clamp::Mirrored)
      b.ghosts = clamp_ghosts(b.rest, b.pinned, Vec3::Zero(), Vec3::UnitX(), 0.1);
  }
  b.material.density = 1000;
  b.material.young = 1e5;
  b.material.poisson = 0.3;
  b.material.volume_stiffness = kv;
  b.material.hourglass = hourglass;
  return b;
}

TEST(ClampMirror, LatticeImagesAreSinglePhyxels) {
  const BodySetup b = small_beam(beam::Clamp::Mirrored);
  const ClampGhosts& c = b.ghosts;
  ASSERT_EQ(c.ghost.size(), 3u * 3u * 3u);
  for (std::size_t k = 0; k < c.ghost.size(); ++k) {
    ASSERT_EQ(c.offset[k + 1] - c.offset[k], 1u);
    const Vec3 ghost = b.rest[c.ghost[k]], image = b.rest[c.source[c.offset[k]]];
    EXPECT_TRUE(b.pinned[c.ghost[k]]);
    EXPECT_FALSE(b.pinned[c.source[c.offset[k]]]);
    EXPECT_EQ(c.weight[c.offset[k]], 1.0);
    EXPECT_NEAR((image - Vec3(-ghost.x(), ghost.y(), ghost.z())).norm(), 0, 1e-12);
  }
}

// u = x g (any vector g) vanishes on the plane; its odd reflection is the same affine field, so
// every free phyxel's F is exact, the ones whose neighbourhood reaches into the wall included.
// Pinned phyxels held at rest put a kink there instead (the old clamp): F is wrong near it.
class ClampMirrorSampling : public ::testing::TestWithParam<double> {};

TEST_P(ClampMirrorSampling, AffineFieldVanishingOnThePlaneIsExact) {
  const Vec3 g(0.03, -0.05, 0.02);
  const Mat3 expected = Mat3::Identity() + g * Vec3::UnitX().transpose();
  double worst[2] = {0, 0};
  for (beam::Clamp clamp : {beam::Clamp::Mirrored, beam::Clamp::Pinned}) {
    Simulator sim(test::single_body(small_beam(clamp, 0, 0, GetParam())));
    Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.pinned[i]) p.position[i] = p.rest[i] + p.rest[i].x() * g;
    const MaterialTable table{sim.setup().bodies[0].material};
    InternalForces forces(p, sim.neighborhoods(), table);
    const std::vector<Mat3> f = forces.deformation_gradients(p);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.pinned[i])
        worst[clamp == beam::Clamp::Pinned] =
            std::max(worst[clamp == beam::Clamp::Pinned], (f[i] - expected).norm());
  }
  EXPECT_LT(worst[0], 1e-10);
  EXPECT_GT(worst[1], 0.2 * g.norm());
}

// Lattice (images are phyxels) and jittered by 0.2 spacing (images interpolated).
INSTANTIATE_TEST_SUITE_P(Jitter, ClampMirrorSampling, ::testing::Values(0.0, 0.2));

class ClampMirrorForces : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

// The energy counts only the free phyxels' rows; a free phyxel's displacement moves its ghost
// too, so its force has the ghost's folded in. Finite differences of the energy check both.
TEST_P(ClampMirrorForces, ForcesAreMinusEnergyGradient) {
  const auto [kv, hg, jitter] = GetParam();
  Simulator sim(test::single_body(small_beam(beam::Clamp::Mirrored, kv, hg, jitter)));
  Phyxels& p = sim.mutable_phyxels();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.02);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.pinned[i])
      p.position[i] =
          p.rest[i] +
          Vec3(0.1 * p.rest[i].x() * p.rest[i].y(), -0.2 * p.rest[i].x() * p.rest[i].x(), 0) +
          Vec3(noise(rng), noise(rng), noise(rng));
  const MaterialTable table{sim.setup().bodies[0].material};
  InternalForces forces(p, sim.neighborhoods(), table);
  std::vector<Vec3> f(p.size());
  forces.compute(p, f);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.pinned[i]) {
      EXPECT_EQ(f[i], Vec3::Zero());
    }
  }
  // The free phyxels near the clamp, whose rows reach the ghosts.
  const double worst = test::worst_force_error(
      p, forces, f, [&](std::size_t i) { return !p.pinned[i] && p.rest[i].x() <= 0.35; });
  EXPECT_LE(worst, 1e-6) << "k_v " << kv << ", hourglass " << hg << ", jitter " << jitter;
}

INSTANTIATE_TEST_SUITE_P(Terms, ClampMirrorForces,
                         ::testing::Values(std::make_tuple(0.0, 0.0, 0.0),
                                           std::make_tuple(2e5, 0.3, 0.0),
                                           std::make_tuple(2e5, 0.3, 0.2)));

std::vector<Vec3> clamped_run(int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  BodySetup b = small_beam(beam::Clamp::Mirrored, 1e5, 0.1, 0.2);  // interpolated images
  b.material.damping = 0.01;
  Simulator sim(test::single_body(b, Vec3(0, -9.81, 0)));
  sim.advance_to(0.03);
  omp_set_num_threads(before);
  return sim.phyxels().position;
}

TEST(ClampMirror, BitIdenticalForOneAndTwoThreads) {
  const std::vector<Vec3> a = clamped_run(1), b = clamped_run(2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a[i][c], b[i][c]) << "phyxel " << i;
}

}  // namespace
}  // namespace pba
