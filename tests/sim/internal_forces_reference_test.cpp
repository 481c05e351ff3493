// The force passes (two edges per instruction, gathered, own force from sum_j d_ij) against a
// straightforward per-edge implementation of the same forces: d_ij built edge by edge from
// M_i, N_i and w~_ij, and every term scattered to both ends of its bond. Covers second-order
// rows, the volume term, hourglass control, clamp ghosts and the viscous pass.
#include <gtest/gtest.h>

#include <random>

#include "sim/clamp_mirror.h"
#include "sim/continuum.h"
#include "sim/internal_forces.h"
#include "sim/mls.h"
#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

// Forces of the elastic energy (viscous = false, `field` = positions) or of its Kelvin-Voigt
// counterpart (viscous = true, `field` = velocities, `elastic_f` = F of the positions).
std::vector<Vec3> reference_forces(const Phyxels& p, const Neighborhoods& nb,
                                   const MaterialParams& m, std::vector<Vec3> field, bool viscous,
                                   const std::vector<Mat3>& elastic_f) {
  const std::size_t n = p.size();
  const ClampGhosts& c = p.ghosts;
  std::vector<std::uint8_t> ghost(n, 0);
  for (std::size_t k = 0; k < c.ghost.size(); ++k) {  // u_ghost = -u(image)
    Vec3 image = Vec3::Zero();
    for (std::uint32_t e = c.offset[k]; e < c.offset[k + 1]; ++e) {
      const std::size_t s = c.source[e];
      image += c.weight[e] * (viscous ? field[s] : Vec3(field[s] - p.rest[s]));
    }
    ghost[c.ghost[k]] = 1;
    field[c.ghost[k]] = viscous ? Vec3(-image) : Vec3(p.rest[c.ghost[k]] - image);
  }
  std::vector<Vec3> force(n, Vec3::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    if (ghost[i]) continue;
    std::vector<Vec3> d;
    Mat3 g = Mat3::Zero();
    for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const std::size_t j = nb.index[e];
      const Vec3 x = p.rest[j] - p.rest[i];
      Vec3 dij = nb.moment_inverse[i] * x;
      if (nb.quadratic_row[i] != Neighborhoods::kNoQuadratic)
        dij += nb.quadratic[nb.quadratic_row[i]] * quadratic_monomials(x);
      d.push_back(nb.weight[e] * dij);
      const Vec3 da = viscous ? Vec3(field[j] - field[i])
                              : Vec3((field[j] - p.rest[j]) - (field[i] - p.rest[i]));
      g += da * d.back().transpose();
    }
    Mat3 dudf;
    Mat3 hf;  // F (elastic) or dF/dt (viscous) of the hourglass error
    double k = m.hourglass * m.young;
    if (!viscous) {
      const Mat3 f = Mat3::Identity() + g;
      const Mat3 strain = green_strain(f);
      dudf = f * hooke_stress(strain, m.lambda(), m.mu());
      dudf += m.volume_stiffness * (f.determinant() - 1.0) * cofactor(f);
      dudf *= p.volume[i];
      hf = f;
    } else {
      const Mat3& f = elastic_f[i];
      const Mat3 rate = 0.5 * (f.transpose() * g + g.transpose() * f);
      dudf = p.volume[i] * m.damping * (f * hooke_stress(rate, m.lambda(), m.mu()));
      hf = g;
      k *= m.damping;
    }
    if (m.hourglass > 0) {
      for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
        const std::size_t j = nb.index[e];
        const Vec3 x = p.rest[j] - p.rest[i];
        const Vec3 error = (field[j] - field[i]) - hf * x;
        const double coeff = k * p.volume[i] * nb.weight[e] * nb.hourglass_scale[i];
        force[j] -= coeff * error;
        force[i] += coeff * error;
        dudf -= coeff * error * x.transpose();
      }
    }
    for (std::uint32_t e = nb.offset[i]; e < nb.offset[i + 1]; ++e) {
      const Vec3 t = dudf * d[e - nb.offset[i]];
      force[nb.index[e]] -= t;
      force[i] += t;
    }
  }
  for (std::size_t k = 0; k < c.ghost.size(); ++k) {  // chain rule back to the sources
    for (std::uint32_t e = c.offset[k]; e < c.offset[k + 1]; ++e)
      force[c.source[e]] -= c.weight[e] * force[c.ghost[k]];
    force[c.ghost[k]].setZero();
  }
  return force;
}

double relative_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff = std::max(diff, (a[i] - b[i]).norm());
    scale = std::max(scale, b[i].norm());
  }
  return diff / scale;
}

struct Case {
  double hourglass;
  bool ghosts;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << "hourglass " << c.hourglass << (c.ghosts ? ", clamp ghosts" : "");
}
class ForcePassesMatchReference : public ::testing::TestWithParam<Case> {};

TEST_P(ForcePassesMatchReference, ElasticAndViscous) {
  const Case cs = GetParam();
  BodySetup b = test::lattice_box(7, 5, 4, 0.1, 0.2);
  for (Vec3& x : b.rest) x.x() -= 0.2;  // two layers behind the plane x = 0
  if (cs.ghosts) {
    b.pinned.assign(b.rest.size(), 0);
    for (std::size_t i = 0; i < b.rest.size(); ++i) b.pinned[i] = b.rest[i].x() < 0;
    b.ghosts = clamp_ghosts(b.rest, b.pinned, Vec3::Zero(), Vec3::UnitX(), 0.1);
  }
  b.material.volume_stiffness = 2e5;
  b.material.hourglass = cs.hourglass;
  b.material.damping = 0.01;
  Simulator sim(test::single_body(b));
  ASSERT_GT(sim.rest_report().second_order, 0u);
  ASSERT_EQ(sim.phyxels().ghosts.empty(), !cs.ghosts);
  Phyxels& p = sim.mutable_phyxels();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, 0.02);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.rest[i];
    p.position[i] = Vec3(1.2 * x.x(), x.y() + 0.3 * x.x() * x.x(), x.z()) +
                    Vec3(noise(rng), noise(rng), noise(rng)) + Vec3(2, -1, 0.5);
    p.velocity[i] = Vec3(noise(rng), noise(rng), noise(rng)) * 10.0;
  }
  const MaterialParams& m = sim.setup().bodies[0].material;
  const MaterialTable table{m};
  InternalForces forces(p, sim.neighborhoods(), table);
  std::vector<Vec3> f(p.size()), fv(p.size());
  forces.compute(p, f);
  const std::vector<Vec3> ref = reference_forces(p, sim.neighborhoods(), m, p.position, false, {});
  EXPECT_LE(relative_difference(f, ref), 1e-12);
  forces.viscous(p, p.velocity, fv);
  const std::vector<Vec3> ref_v =
      reference_forces(p, sim.neighborhoods(), m, p.velocity, true, forces.last_gradients());
  EXPECT_LE(relative_difference(fv, ref_v), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Terms, ForcePassesMatchReference,
                         ::testing::Values(Case{0.0, false}, Case{0.3, false}, Case{0.0, true},
                                           Case{0.3, true}));

}  // namespace
}  // namespace pba
