// Static cantilever under its own weight against beam theory (peers.md §2.3): a square beam,
// clamped by pinning the phyxels behind its root face, settled by dynamic relaxation and
// compared with the Timoshenko deflection (Euler-Bernoulli plus shear) at the tip phyxels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

struct CantileverResult {
  double simulated = 0, theory = 0, error = 0;  // tip deflection (m, downwards) and rel. error
  std::size_t phyxels = 0;
  double neighbours = 0;
  int quarters = 0;  // quarter periods of relaxation until settled (0 = not settled)
};

// Beam of free length L = 8 H along x, square H x H section, H = n_h spacings; the clamp is
// 3 layers of pinned phyxels behind the root face x = 0. Small deflection (about L / 250), so
// linear theory applies.
CantileverResult cantilever(int n_h, int max_quarters = 40, double support_factor = 1.5) {
  const double h_beam = 0.05, length = 8 * h_beam, a = h_beam / n_h;
  const int clamp_layers = 3, n_x = 8 * n_h + clamp_layers;
  BodySetup b = test::lattice_box(n_x, n_h, n_h, a, 0.0);
  b.material.young = 1e8;
  b.material.poisson = 0.3;
  b.material.density = 1000;
  for (Vec3& x : b.rest) x.x() -= clamp_layers * a;
  for (const Vec3& x : b.rest) b.pinned.push_back(x.x() < 0);
  const double g = 9.81;
  SimulationSetup s = test::single_body(b, Vec3(0, -g, 0));
  s.rest.support_factor = support_factor;
  s.cfl = 0.9;  // of the measured limit 2 / omega_max: quasi-static, so no margin for impacts needed
  Simulator sim(s);
  CantileverResult result;

  // Dynamic relaxation: mass-proportional velocity damping v *= exp(-c dt), c = 1.6 omega_1 of
  // beam theory, about critical (c = 2 omega) for the ~20% softer discrete beam; it changes only
  // the path, not the static equilibrium. Run until the tip moves less than 1e-4 of its
  // deflection over a quarter period.
  const MaterialParams& m = b.material;
  const double inertia = std::pow(h_beam, 4) / 12, area = h_beam * h_beam;
  const double omega1 =
      1.8751 * 1.8751 / (length * length) * std::sqrt(m.young * inertia / (m.density * area));
  const double dt = sim.time_step();
  const double keep = std::exp(-1.6 * omega1 * dt);
  const long chunk = static_cast<long>(std::ceil(0.5 * M_PI / omega1 / dt));
  std::vector<std::size_t> tip;
  for (std::size_t i = 0; i < sim.phyxels().size(); ++i)
    if (sim.phyxels().rest[i].x() > length - a) tip.push_back(i);
  const auto tip_deflection = [&] {
    double u = 0;
    for (std::size_t i : tip) u += sim.phyxels().rest[i].y() - sim.phyxels().position[i].y();
    return u / tip.size();
  };
  double last = 0;
  for (int c = 1; c <= max_quarters; ++c) {
    for (long k = 0; k < chunk; ++k) {
      sim.step(dt);
      for (Vec3& v : sim.mutable_phyxels().velocity) v *= keep;
    }
    const double now = tip_deflection();
    const bool settled = c >= 6 && std::abs(now - last) < 1e-4 * std::abs(now);
    last = now;
    if (settled) {
      result.quarters = c;
      break;
    }
  }

  // Tip: the last layer of phyxels; theory evaluated at their mean rest x.
  const Phyxels& p = sim.phyxels();
  double tip_x = 0;
  for (std::size_t i : tip) tip_x += p.rest[i].x() / tip.size();
  const double q = m.density * g * area;  // load per length
  const double shear = m.mu(), nu = m.poisson;
  const double kappa = 10 * (1 + nu) / (12 + 11 * nu);  // Cowper, square section
  const double x = tip_x, l = length;
  const double bending = q * x * x * (6 * l * l - 4 * l * x + x * x) / (24 * m.young * inertia);
  const double shear_part = q * (l * x - 0.5 * x * x) / (kappa * shear * area);
  CantileverResult& r = result;
  r.simulated = last;
  r.theory = bending + shear_part;
  r.error = r.simulated / r.theory - 1;
  r.phyxels = p.size();
  r.neighbours = sim.rest_report().neighbors_mean;
  return r;
}

// Six phyxels through the thickness (1836 phyxels, ~5 s on 2 cores). Measured: +23.5% (too
// soft). The plain first-order MLS gradient underestimates the bending strain of the outermost
// layer, whose one-sided neighbourhood fits the linear field at its centroid rather than at the
// phyxel; the outer layers carry most of the bending energy, so thin beams come out soft, and
// the error falls about as spacing^2 (+55.6%, +23.5%, +13.6% at 4, 6, 8 phyxels through
// H; docs/physics.md). The band 10%..30% is that measurement with room for small changes of the
// rest state (neighbour choice, lattice jitter), while the known implementation errors land
// outside it: MKN04's strain without the 1/2 (4x stiffer: about -70%), a halved shear term in
// the stress (tens of percent softer), h = 3 r_bar (PAPER.md: about +50% more).
TEST(Cantilever, TipDeflectionUnderGravityMatchesBeamTheory) {
  const CantileverResult r = cantilever(6);
  RecordProperty("error", std::to_string(r.error));
  RecordProperty("quarter_periods", r.quarters);
  ASSERT_GT(r.quarters, 0) << "did not settle";
  EXPECT_GT(r.error, 0.10) << "simulated " << r.simulated << " m, theory " << r.theory << " m";
  EXPECT_LT(r.error, 0.30) << "simulated " << r.simulated << " m, theory " << r.theory << " m";
}

// Throwaway measurement across spacings (run with --gtest_also_run_disabled_tests).
TEST(Cantilever, DISABLED_ErrorPerSpacing) {
  for (int n_h : {4, 6, 8}) {
    const CantileverResult r = cantilever(n_h);
    std::printf(
        "n_h %d phyxels %zu neighbours %.1f quarters %d simulated %.6e theory %.6e error "
        "%+.2f%%\n",
        n_h, r.phyxels, r.neighbours, r.quarters, r.simulated, r.theory, 100 * r.error);
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace pba
