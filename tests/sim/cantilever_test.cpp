// Static cantilever under its own weight against beam theory (peers.md §2.3): a square beam,
// clamped by pinning the phyxels behind its root face, settled by dynamic relaxation and
// compared with the Timoshenko deflection (Euler-Bernoulli plus shear) at the tip phyxels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/simulator.h"
#include "static_cantilever.h"
#include "test_bodies.h"

namespace pba {
namespace {

struct CantileverResult {
  double simulated = 0, theory = 0, error = 0;  // tip deflection (m, downwards) and rel. error
  // Theory and error with the root at the discrete clamp's plane, x = -a (below).
  double theory_at_clamp_plane = 0, error_at_clamp_plane = 0;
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
  s.cfl = 0.9;  // of the measured limit 2 / omega_max: quasi-static, no margin for impacts
  Simulator sim(s);
  const MaterialParams& m = b.material;
  const beam::StaticTip tip = beam::relax_to_static_tip(sim, m, h_beam, length, a, max_quarters);
  CantileverResult r;
  r.quarters = tip.quarters;
  r.simulated = tip.deflection;
  r.theory = beam::cantilever_deflection(m, h_beam, g, tip.x, length);
  r.error = r.simulated / r.theory - 1;
  r.theory_at_clamp_plane = beam::cantilever_deflection(m, h_beam, g, tip.x + a, length + a);
  r.error_at_clamp_plane = r.simulated / r.theory_at_clamp_plane - 1;
  r.phyxels = sim.phyxels().size();
  r.neighbours = sim.rest_report().neighbors_mean;
  return r;
}

// Four phyxels through the thickness (560 phyxels, ~3 s on one thread). Two comparisons:
// - against Timoshenko with the root at the wall face x = 0 (the intended clamp): measured
//   +17.5%. Of that, the free-free beam (beam_vibration_test) shows about +6% is the operator
//   (nodal quadrature, 1 - 1/n^2 of EI at n = 4); the rest is the clamp. A nodal gradient at x
//   spans x - a .. x + a, so of the phyxels near the root, every other layer couples to the
//   last pinned layer (x = -a/2) and the others to the one behind it (x = -3a/2): the discrete
//   clamp acts about one spacing behind the face (measured 0.8-0.9 a), a length error that
//   falls only as a / L (docs/physics.md).
// - against the same theory with the root at that plane, x = -a: measured +3.9% (+1.0% at
//   six phyxels through H).
// Bands: 12%..24% and -1%..+6%. The plain first-order MLS gives +55.6% / +40% and fails both,
// as do strain without the 1/2 (about -70%) and h = 3 r_bar.
TEST(Cantilever, TipDeflectionUnderGravityMatchesBeamTheory) {
  const CantileverResult r = cantilever(4);
  RecordProperty("error", std::to_string(r.error));
  RecordProperty("error_at_clamp_plane", std::to_string(r.error_at_clamp_plane));
  RecordProperty("quarter_periods", r.quarters);
  ASSERT_GT(r.quarters, 0) << "did not settle";
  EXPECT_GT(r.error, 0.12) << "simulated " << r.simulated << " m, theory " << r.theory << " m";
  EXPECT_LT(r.error, 0.24) << "simulated " << r.simulated << " m, theory " << r.theory << " m";
  EXPECT_GT(r.error_at_clamp_plane, -0.01)
      << "simulated " << r.simulated << " m, theory " << r.theory_at_clamp_plane << " m";
  EXPECT_LT(r.error_at_clamp_plane, 0.06)
      << "simulated " << r.simulated << " m, theory " << r.theory_at_clamp_plane << " m";
}

// Throwaway measurement across spacings (run with --gtest_also_run_disabled_tests).
TEST(Cantilever, DISABLED_ErrorPerSpacing) {
  for (int n_h : {4, 6, 8}) {
    const CantileverResult r = cantilever(n_h);
    std::printf(
        "n_h %d phyxels %zu neighbours %.1f quarters %d simulated %.6e theory %.6e error "
        "%+.2f%% at the clamp plane %+.2f%%\n",
        n_h, r.phyxels, r.neighbours, r.quarters, r.simulated, r.theory, 100 * r.error,
        100 * r.error_at_clamp_plane);
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace pba
