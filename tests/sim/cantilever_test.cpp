// Static cantilever under its own weight against beam theory (peers.md §2.3): a square beam,
// clamped by pinning the phyxels behind its root face, settled by dynamic relaxation and
// compared with the Timoshenko deflection (Euler-Bernoulli plus shear) at the tip phyxels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim/simulator.h"
#include "test_bodies.h"

namespace pba {
namespace {

struct CantileverResult {
  double simulated = 0, theory = 0, error = 0;  // tip deflection (m, downwards) and rel. error
  std::size_t phyxels = 0;
  double neighbours = 0;
};

// Beam of free length L = 8 H along x, square H x H section, H = n_h spacings; the clamp is
// 3 layers of pinned phyxels behind the root face x = 0. Small deflection (about L / 250), so
// linear theory applies.
CantileverResult cantilever(int n_h, double support_factor = 1.5) {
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
  Simulator sim(s);

  // Dynamic relaxation: mass-proportional velocity damping at about critical for the first
  // bending mode; it changes only the path, not the static equilibrium.
  const MaterialParams& m = b.material;
  const double inertia = std::pow(h_beam, 4) / 12, area = h_beam * h_beam;
  const double omega1 =
      1.8751 * 1.8751 / (length * length) * std::sqrt(m.young * inertia / (m.density * area));
  const double dt = sim.time_step();
  const double keep = std::exp(-2.0 * omega1 * dt);
  const double period = 2 * M_PI / omega1;
  const long steps = static_cast<long>(std::ceil(3.0 * period / dt));
  for (long k = 0; k < steps; ++k) {
    sim.step(dt);
    for (Vec3& v : sim.mutable_phyxels().velocity) v *= keep;
  }

  // Tip: the last layer of phyxels; theory evaluated at their mean rest x.
  const Phyxels& p = sim.phyxels();
  double tip_x = 0, tip_u = 0;
  int count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.rest[i].x() > length - a)
      tip_x += p.rest[i].x(), tip_u += p.position[i].y() - p.rest[i].y(), ++count;
  tip_x /= count;
  tip_u /= count;
  const double q = m.density * g * area;  // load per length
  const double shear = m.mu(), nu = m.poisson;
  const double kappa = 10 * (1 + nu) / (12 + 11 * nu);  // Cowper, square section
  const double x = tip_x, l = length;
  const double bending = q * x * x * (6 * l * l - 4 * l * x + x * x) / (24 * m.young * inertia);
  const double shear_part = q * (l * x - 0.5 * x * x) / (kappa * shear * area);
  CantileverResult r;
  r.simulated = -tip_u;
  r.theory = bending + shear_part;
  r.error = r.simulated / r.theory - 1;
  r.phyxels = p.size();
  r.neighbours = sim.rest_report().neighbors_mean;
  return r;
}

// Throwaway measurement across spacings (run with --gtest_also_run_disabled_tests).
TEST(Cantilever, DISABLED_ErrorPerSpacing) {
  for (int n_h : {4, 6, 8}) {
    const CantileverResult r = cantilever(n_h);
    std::printf("n_h %d phyxels %zu neighbours %.1f simulated %.6e theory %.6e error %+.2f%%\n",
                n_h, r.phyxels, r.neighbours, r.simulated, r.theory, 100 * r.error);
  }
}

}  // namespace
}  // namespace pba
