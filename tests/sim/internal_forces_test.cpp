// Patch test, forces against finite differences of the energy, momentum conservation and
// rotation invariance of the MLS elasticity (docs/method.md).
#include "sim/internal_forces.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "force_check.h"
#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

Simulator make_sim(double kv = 0, double hourglass = 0, double jitter = 0.2,
                   ElasticModel model = ElasticModel::StVK) {
  BodySetup b = test::lattice_box(6, 5, 4, 0.1, jitter);
  b.material.model = model;
  b.material.volume_stiffness = kv;
  b.material.hourglass = hourglass;
  return Simulator(test::single_body(b));
}

void deform(Phyxels& p, const std::function<Vec3(const Vec3&)>& map) {
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = map(p.rest[i]);
}

TEST(MlsPatchTest, AffineFieldGivesExactGradient) {
  Simulator sim = make_sim();
  ASSERT_EQ(sim.rest_report().regularized, 0u);
  Mat3 a;
  a << 0.3, -0.1, 0.05, 0.2, -0.25, 0.1, -0.07, 0.15, 0.4;
  const Vec3 b(0.1, -0.2, 0.3);
  deform(sim.mutable_phyxels(), [&](const Vec3& x) { return Vec3(x + a * x + b); });
  const std::vector<Mat3> f = sim.deformation_gradients();
  const Mat3 expect = Mat3::Identity() + a;
  double worst = 0;
  for (const Mat3& fi : f) worst = std::max(worst, (fi - expect).norm() / expect.norm());
  EXPECT_LE(worst, 1e-10);  // every phyxel, boundary ones included: MLS is linearly consistent
  EXPECT_GT(sim.rest_report().second_order, 0u);  // the second-order rows included
}

// Bending (u_x = k x y, the field of a beam's outer fibres) on an unjittered box: the
// first-order fit at a surface phyxel returns the strain of a point inside the body
// (docs/physics.md); the second-order rows make it exact at every phyxel, faces, edges and
// corners included.
// Largest error of F for the bending field u_x = k x y on an unjittered 6 x 5 x 4 box, over
// the phyxels on faces (one box face within a spacing) and on edges or corners (two or three).
struct BendingErrors {
  double faces = 0, edges = 0;
};
BendingErrors bending_gradient_errors(bool second_order) {
  const double a = 0.1, k = 0.2;
  const Vec3 size(6 * a, 5 * a, 4 * a);
  SimulationSetup s = test::single_body(test::lattice_box(6, 5, 4, a, 0.0));
  s.rest.second_order = second_order;
  Simulator sim(s);
  deform(sim.mutable_phyxels(),
         [&](const Vec3& x) { return Vec3(x + Vec3(k * x.x() * x.y(), 0, 0)); });
  const std::vector<Mat3> f = sim.deformation_gradients();
  BendingErrors out;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const Vec3& x = sim.phyxels().rest[i];
    Mat3 expect = Mat3::Identity();
    expect(0, 0) += k * x.y(), expect(0, 1) += k * x.x();
    int normals = 0;
    for (int c = 0; c < 3; ++c) normals += x[c] < a || x[c] > size[c] - a;
    double& worst = normals == 1 ? out.faces : out.edges;
    worst = std::max(worst, (f[i] - expect).norm() / (k * a));
  }
  return out;
}

// Bending (the field of a beam's outer fibres): the first-order fit at a surface phyxel returns
// the strain of a point inside the body (docs/physics.md); the second-order rows make it exact
// on faces. Edge and corner rows whose second-order fit would cost more than twice the
// stiffness (the stable step) stay linear: no worse than before. (A beam's long edges do get it.)
TEST(MlsPatchTest, BendingFieldGivesExactGradientOnFaces) {
  const BendingErrors plain = bending_gradient_errors(false);
  const BendingErrors second = bending_gradient_errors(true);
  EXPECT_GT(plain.faces, 0.1);  // relative to k a
  EXPECT_LE(second.faces, 1e-9);
  EXPECT_LE(second.edges, plain.edges * (1 + 1e-9));
}

class RigidMotion : public ::testing::TestWithParam<ElasticModel> {};

TEST_P(RigidMotion, HasNoStrainAndNoForce) {
  Simulator sim = make_sim(1e5, 0.5, 0.2, GetParam());
  const Mat3 r = Eigen::AngleAxisd(1.1, Vec3(1, 2, -0.5).normalized()).toRotationMatrix();
  deform(sim.mutable_phyxels(), [&](const Vec3& x) { return Vec3(r * x + Vec3(3, -1, 2)); });
  Phyxels& p = sim.mutable_phyxels();
  const MaterialTable table{sim.setup().bodies[0].material};
  InternalForces forces(p, sim.neighborhoods(), table);
  std::vector<Vec3> f(p.size());
  forces.compute(p, f);
  double fmax = 0;
  for (const Vec3& v : f) fmax = std::max(fmax, v.norm());
  EXPECT_LT(fmax, 1e-9);
  EXPECT_LT(std::abs(forces.energy(p).total()), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Models, RigidMotion,
                         ::testing::Values(ElasticModel::StVK, ElasticModel::NeoHookean));

// k_v, hourglass, model, plastic strain.
using ForceTerms = std::tuple<double, double, ElasticModel, bool>;
class ForceEnergyConsistency : public ::testing::TestWithParam<ForceTerms> {};

TEST_P(ForceEnergyConsistency, ForcesAreMinusEnergyGradient) {
  const auto [kv, hg, model, plastic] = GetParam();
  Simulator sim = make_sim(kv, hg, 0.2, model);
  Phyxels& p = sim.mutable_phyxels();
  std::mt19937_64 rng(3);
  if (plastic) {  // a deviatoric-plus-volumetric plastic strain of a few per cent
    std::uniform_real_distribution<double> u(-0.03, 0.03);
    p.plastic_strain.resize(p.size());
    for (Mat3& e : p.plastic_strain) {
      e << u(rng), u(rng), u(rng), 0, u(rng), u(rng), 0, 0, u(rng);
      e = (0.5 * (e + e.transpose())).eval();
    }
  }
  std::normal_distribution<double> noise(0, 0.02);  // 20% of the spacing: large deformation
  const Mat3 r = Eigen::AngleAxisd(0.7, Vec3(0, 1, 1).normalized()).toRotationMatrix();
  deform(p, [&](const Vec3& x) {
    return Vec3(r * Vec3(x.x() * 1.3, x.y() * 0.8 + 0.3 * x.x() * x.x(), x.z()) +
                Vec3(noise(rng), noise(rng), noise(rng)));
  });
  const MaterialTable table{sim.setup().bodies[0].material};
  InternalForces forces(p, sim.neighborhoods(), table);
  std::vector<Vec3> f(p.size());
  forces.compute(p, f);
  const double worst =
      test::worst_force_error(p, forces, f, [](std::size_t i) { return i % 7 == 0; });
  EXPECT_LE(worst, 1e-6) << "k_v " << kv << ", hourglass " << hg;
}

constexpr ElasticModel kStVK = ElasticModel::StVK, kNeo = ElasticModel::NeoHookean;
INSTANTIATE_TEST_SUITE_P(
    Terms, ForceEnergyConsistency,
    ::testing::Values(ForceTerms{0.0, 0.0, kStVK, false}, ForceTerms{2e5, 0.0, kStVK, false},
                      ForceTerms{0.0, 0.3, kStVK, false}, ForceTerms{2e5, 0.3, kStVK, false},
                      ForceTerms{0.0, 0.0, kStVK, true}, ForceTerms{0.0, 0.0, kNeo, false},
                      ForceTerms{2e5, 0.3, kNeo, false}, ForceTerms{0.0, 0.0, kNeo, true}));

// The hourglass term alone (forces with it minus forces without, energy().hourglass) on a
// jittered lattice with second-order surface rows, where its moment through F_i does not vanish:
// forces are minus its energy's gradient, and one weight per row keeps the row's total stiffness
// sum_j c_ij of the per-bond form w~_ij / sum_j w~_ij / max(|x_ij|^2, (0.3 r_bar_i)^2).
TEST(HourglassControl, ForcesAreMinusItsEnergyGradientAndRowTotalsAreKept) {
  Simulator sim = make_sim(0, 0.3, 0.2);
  ASSERT_GT(sim.rest_report().second_order, 0u);
  const Neighborhoods& nb = sim.neighborhoods();
  Phyxels& p = sim.mutable_phyxels();
  for (std::size_t i = 0; i < p.size(); ++i) {
    double wsum = 0, per_bond = 0;
    for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const double r2 = (p.rest[nb.index[e]] - p.rest[i]).squaredNorm();
      wsum += nb.weight[e];
      per_bond += nb.weight[e] / std::max(r2, 0.09 * p.mean_spacing[i] * p.mean_spacing[i]);
    }
    EXPECT_NEAR(nb.hourglass_scale[i] * wsum, per_bond / wsum, 1e-12 * per_bond / wsum) << i;
  }
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0, 0.02);
  const Mat3 r = Eigen::AngleAxisd(0.5, Vec3(1, 0, 1).normalized()).toRotationMatrix();
  deform(p, [&](const Vec3& x) {
    return Vec3(r * Vec3(x.x() * 1.2, x.y() + 0.4 * x.x() * x.z(), x.z() * 0.9) +
                Vec3(noise(rng), noise(rng), noise(rng)));
  });
  MaterialParams without = sim.setup().bodies[0].material;
  without.hourglass = 0;
  const MaterialTable with_table{sim.setup().bodies[0].material}, without_table{without};
  InternalForces with(p, nb, with_table), plain(p, nb, without_table);
  std::vector<Vec3> f(p.size()), f0(p.size());
  with.compute(p, f);
  plain.compute(p, f0);
  double fscale = 0, worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) fscale = std::max(fscale, (f[i] - f0[i]).norm());
  ASSERT_GT(fscale, 0);
  const double eps = 1e-6;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x0 = p.position[i][c];
      p.position[i][c] = x0 + eps;
      const double up = with.energy(p).hourglass;
      p.position[i][c] = x0 - eps;
      const double down = with.energy(p).hourglass;
      p.position[i][c] = x0;
      const double hourglass_force = f[i][c] - f0[i][c];
      worst = std::max(worst, std::abs(hourglass_force + (up - down) / (2 * eps)) / fscale);
    }
  EXPECT_LE(worst, 1e-6);
}

// A checkerboard displacement u_i = a (-1)^(i+j+k) e_z of a regular lattice is a zero-energy mode
// of the MLS elasticity (each symmetric neighbourhood sees F = I): deep inside, the elastic
// forces vanish, and only hourglass control pushes each phyxel back.
TEST(HourglassControl, ResistsTheZigZagMode) {
  constexpr int kN = 10;
  BodySetup b = test::lattice_box(kN, kN, kN, 0.1, 0.0);
  b.material.hourglass = 0.1;
  Simulator sim(test::single_body(b));
  Phyxels& p = sim.mutable_phyxels();
  const double a = 1e-3;
  std::vector<int> sign(p.size());
  std::vector<std::uint8_t> deep(p.size());
  for (std::size_t n = 0; n < p.size(); ++n) {
    const int i = static_cast<int>(n) / (kN * kN), j = static_cast<int>(n) / kN % kN,
              k = static_cast<int>(n) % kN;
    sign[n] = (i + j + k) % 2 ? -1 : 1;
    deep[n] = std::min({i, j, k, kN - 1 - i, kN - 1 - j, kN - 1 - k}) >= 4;
    p.position[n] = p.rest[n] + Vec3(0, 0, a * sign[n]);
  }
  MaterialParams without = sim.setup().bodies[0].material;
  without.hourglass = 0;
  const MaterialTable with_table{sim.setup().bodies[0].material}, without_table{without};
  InternalForces with(p, sim.neighborhoods(), with_table),
      plain(p, sim.neighborhoods(), without_table);
  std::vector<Vec3> f(p.size()), f0(p.size());
  with.compute(p, f);
  plain.compute(p, f0);
  int checked = 0;
  for (std::size_t n = 0; n < p.size(); ++n) {
    if (!deep[n]) continue;
    ++checked;
    // Hourglass restoring force on the order of k v a / spacing^2 (k = 0.1 E).
    const double scale = 0.1 * b.material.young * 1e-3 * a / 1e-2;
    EXPECT_LT(f0[n].norm(), 1e-9 * scale) << n;
    EXPECT_LT(f[n].z() * sign[n], -0.1 * scale) << n;
    EXPECT_LT(std::hypot(f[n].x(), f[n].y()), 1e-9 * scale) << n;
  }
  EXPECT_EQ(checked, 8);
}

TEST(InternalForces, ConserveLinearAndAngularMomentum) {
  Simulator sim = make_sim(2e5, 0.3);
  Phyxels& p = sim.mutable_phyxels();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.03);
  deform(p, [&](const Vec3& x) { return Vec3(x + Vec3(noise(rng), noise(rng), noise(rng))); });
  const MaterialTable table{sim.setup().bodies[0].material};
  InternalForces forces(p, sim.neighborhoods(), table);
  std::vector<Vec3> f(p.size());
  forces.compute(p, f);
  Vec3 sum = Vec3::Zero(), torque = Vec3::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum += f[i];
    torque += p.position[i].cross(f[i]);
    scale += f[i].norm();
  }
  EXPECT_LT(sum.norm(), 1e-12 * scale);
  EXPECT_LT(torque.norm(), 1e-11 * scale);
}

// F_i of the force pass is kept only for the stages that read it (damping, plasticity, flow:
// keep_gradients), so an elastic job holds 72 B per phyxel less; kept, they are the gradients at
// the positions of the last pass. det F for the watchdog comes without them.
TEST(InternalForces, KeepsTheForcePassGradientsOnlyWhenAsked) {
  Simulator sim = make_sim(2e5, 0.3);
  Phyxels& p = sim.mutable_phyxels();
  deform(p, [](const Vec3& x) { return Vec3(x + 0.05 * Vec3(x.y() * x.y(), -x.z(), x.x())); });
  const MaterialTable table{sim.setup().bodies[0].material};
  InternalForces forces(p, sim.neighborhoods(), table);
  std::vector<Vec3> f(p.size());
  forces.compute(p, f);
  EXPECT_TRUE(forces.last_gradients().empty());
  const std::vector<Mat3> expect = forces.deformation_gradients(p);
  const std::vector<double> det = forces.gradient_determinants(p);
  forces.keep_gradients();
  forces.compute(p, f);
  ASSERT_EQ(forces.last_gradients().size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(forces.last_gradients()[i], expect[i]) << i;
    EXPECT_EQ(det[i], expect[i].determinant()) << i;
  }
  MaterialParams damped = table[0];
  damped.damping = 0.01;
  const MaterialTable damped_table{damped};
  EXPECT_EQ(InternalForces(p, sim.neighborhoods(), damped_table).last_gradients().size(), p.size());
}

}  // namespace
}  // namespace pba
