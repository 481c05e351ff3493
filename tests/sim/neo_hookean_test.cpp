// The stable neo-Hookean model (continuum.h): the same Hooke law as StVK at small strain, and a
// restoring force where StVK has none. (Force-energy consistency and momentum:
// internal_forces_test.)
#include <gtest/gtest.h>

#include <random>

#include "sim/continuum.h"
#include "sim/internal_forces.h"
#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

BodySetup box(ElasticModel model) {
  BodySetup b = test::lattice_box(6, 5, 4, 0.1, 0.2);
  b.material.model = model;
  return b;
}

std::vector<Vec3> forces_of(Simulator& sim) {
  Phyxels& p = sim.mutable_phyxels();
  const MaterialTable table{sim.setup().bodies[0].material};
  InternalForces forces(p, sim.neighborhoods(), table);
  std::vector<Vec3> f(p.size());
  forces.compute(p, f);
  return f;
}

// At a strain of 1e-5 the two models' forces differ by O(strain^2): a relative 1e-4 at most.
TEST(NeoHookean, LinearisesToTheSameHookeLawAsStVK) {
  Simulator stvk(test::single_body(box(ElasticModel::StVK)));
  Simulator neo(test::single_body(box(ElasticModel::NeoHookean)));
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, 1e-6);  // 1e-5 of the spacing
  for (std::size_t i = 0; i < stvk.phyxels().size(); ++i) {
    const Vec3 u(noise(rng), noise(rng), noise(rng));
    stvk.mutable_phyxels().position[i] += u;
    neo.mutable_phyxels().position[i] += u;
  }
  const std::vector<Vec3> a = forces_of(stvk), b = forces_of(neo);
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff = std::max(diff, (a[i] - b[i]).norm());
    scale = std::max(scale, a[i].norm());
  }
  EXPECT_GT(scale, 0);
  EXPECT_LT(diff, 1e-4 * scale);
}

// Smallest det F and largest Green strain of a box that starts mirrored through its middle plane
// (F = diag(1, -1, 1), every phyxel inverted) and is left to move for 1.5 s, damped, with the
// render jobs' hourglass control (without it, MLS zero-energy modes can trap a half-recovered
// state).
struct AfterInversion {
  double min_det, max_strain;
};
AfterInversion release_inverted(ElasticModel model) {
  BodySetup b = box(model);
  b.material.damping = 0.01;
  b.material.hourglass = 0.1;
  Simulator sim(test::single_body(b));
  Phyxels& p = sim.mutable_phyxels();
  for (Vec3& x : p.position) x.y() = 0.5 - x.y();
  sim.advance_to(1.5);
  AfterInversion out{INFINITY, 0};
  for (const Mat3& f : sim.deformation_gradients()) {
    out.min_det = std::min(out.min_det, f.determinant());
    out.max_strain = std::max(out.max_strain, green_strain(f).norm());
  }
  return out;
}

// StVK sees a mirrored body as unstrained (F^T F = I) and leaves it inside out; neo-Hookean's
// volume term pushes every phyxel back through J = 0 to the original shape.
TEST(NeoHookean, TurnsAnInvertedBodyBackWhereStVKLeavesItInsideOut) {
  const AfterInversion stvk = release_inverted(ElasticModel::StVK);
  EXPECT_LT(stvk.min_det, -0.99);
  const AfterInversion neo = release_inverted(ElasticModel::NeoHookean);
  EXPECT_GT(neo.min_det, 0.98);
  EXPECT_LT(neo.max_strain, 0.01);  // back to its shape (it may spin: the jitter is uneven)
}

}  // namespace
}  // namespace pba
