// Static cantilever under its own weight against beam theory (peers.md §2.3): a square beam,
// clamped by the phyxels behind its root face (mirrored ghosts), settled by dynamic relaxation
// and compared with the Timoshenko deflection (Euler-Bernoulli plus shear) at the tip phyxels.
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
  // Theory and error with the root one spacing behind the face, x = -a, where the pinned
  // clamp acts (docs/physics.md).
  double theory_at_clamp_plane = 0, error_at_clamp_plane = 0;
  std::size_t phyxels = 0;
  double neighbours = 0;
  int quarters = 0;  // quarter periods of relaxation until settled (0 = not settled)
};

// Beam of free length L = 8 H along x, square H x H section, H = n_h spacings; the clamp is
// 3 layers of pinned phyxels behind the root face x = 0, mirrored ghosts by default. Small
// deflection (about L / 250), so linear theory applies.
CantileverResult cantilever(int n_h, beam::Clamp clamp = beam::Clamp::Mirrored,
                            int max_quarters = 40, double support_factor = 1.5) {
  const double h_beam = 0.05, length = 8 * h_beam, a = h_beam / n_h;
  BodySetup b = beam::clamped_beam(8 * n_h, 3, n_h, a, clamp);
  b.material.young = 1e8;
  b.material.poisson = 0.3;
  b.material.density = 1000;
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

// Four phyxels through the thickness (560 phyxels, ~3 s on one thread), clamped by mirrored
// ghosts (sim/clamp_mirror.h), against Timoshenko with the root at the wall face x = 0.
// Measured +5.6%. What is left is the operator, not the clamp: nodal integration sums the
// bending energy over the cell centres, sum y_c^2 a = (1 - 1/n^2) I, so a beam four phyxels
// thick is (1/(1 - 1/16) - 1) = 6.7% too soft (free-free period +2.8%, beam_vibration_test);
// it falls as 1/n^2 (+2.1% at n = 6, docs/accuracy.md). The band 3%..8% fails for the old
// clamp of pinned phyxels held at rest (+17.5%: the kernel smooths the kink the wall puts into
// the displacement field, and the clamp acts about one spacing behind the face), for the plain
// first-order MLS (+40%), strain without the 1/2 (about -70%) and h = 3 r_bar.
TEST(Cantilever, TipDeflectionUnderGravityMatchesBeamTheory) {
  const CantileverResult r = cantilever(4);
  RecordProperty("error", std::to_string(r.error));
  RecordProperty("quarter_periods", r.quarters);
  ASSERT_GT(r.quarters, 0) << "did not settle";
  EXPECT_GT(r.error, 0.03) << "simulated " << r.simulated << " m, theory " << r.theory << " m";
  EXPECT_LT(r.error, 0.08) << "simulated " << r.simulated << " m, theory " << r.theory << " m";
}

// Throwaway measurement across spacings (run with --gtest_also_run_disabled_tests).
TEST(Cantilever, DISABLED_ErrorPerSpacing) {
  for (int n_h : {4, 6, 8})
    for (beam::Clamp c : {beam::Clamp::Mirrored, beam::Clamp::Pinned}) {
      const CantileverResult r = cantilever(n_h, c);
      std::printf("%s ", c == beam::Clamp::Mirrored ? "mirrored" : "pinned");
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
