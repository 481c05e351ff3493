// First bending period of a free-free and of a clamped beam against Timoshenko beam theory
// (peers.md §2.4). The free-free beam (no clamp, gravity or damping) isolates the elastic
// operator's bulk and surface error (the second-order surface gradient, nodal integration);
// the clamped one adds the clamp's (mirrored ghosts, sim/clamp_mirror.h).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/simulator.h"
#include "static_cantilever.h"
#include "test_bodies.h"
#include "timoshenko_beam.h"

namespace pba {
namespace {

// Square beam, side H = 0.05 m = 4 spacings, length 8 H (512 phyxels; clamped: 3 more layers
// behind x = 0, 560), plucked along the reference mode shape (amplitude 1e-3 L, linear regime);
// the period is timed from the zero crossings of the mean transverse displacement of the end
// layer over about 2.5 periods.
double period_error(bool second_order, beam::Clamp clamp = beam::Clamp::Mirrored,
                    bool clamped = false) {
  const int n_h = 4;
  const double side = 0.05, length = 8 * side, a = side / n_h;
  BodySetup b = beam::clamped_beam(8 * n_h, clamped ? 3 : 0, n_h, a, clamp);
  b.material.young = 1e8;
  b.material.poisson = 0.3;
  b.material.density = 1000;
  SimulationSetup s = test::single_body(b);
  s.rest.second_order = second_order;
  s.cfl = 0.9;  // of the measured limit 2 / omega_max; nothing but the mode is excited
  Simulator sim(s);
  Phyxels& p = sim.mutable_phyxels();
  std::vector<double> xs;
  for (const Vec3& x : p.rest) xs.push_back(x.x());
  const test::BeamMode ref = test::timoshenko_first_mode(length, side, 1e8, 0.3, 1000, clamped, xs);
  std::vector<std::size_t> end;
  double w_end = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.rest[i].x() > length - a) end.push_back(i), w_end += ref.w[i];
  w_end /= end.size();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.pinned[i]) p.velocity[i] = Vec3(0, 1e-3 * length * ref.omega * ref.w[i] / w_end, 0);

  const double period = 2 * M_PI / ref.omega, dt = sim.time_step();
  const long steps = static_cast<long>(std::ceil(2.6 * period / dt));
  std::vector<double> crossings;
  double prev = 0;
  for (long k = 1; k <= steps; ++k) {
    sim.step(dt);
    double y = 0;
    for (std::size_t i : end) y += (p.position[i].y() - p.rest[i].y()) / end.size();
    if (k * dt > 0.25 * period && (prev < 0) != (y < 0))
      crossings.push_back((k - 1) * dt + dt * prev / (prev - y));
    prev = y;
  }
  if (crossings.size() < 2) return NAN;
  const double measured = 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
  return measured / period - 1;
}

// Measured: +2.8% (the plain first-order MLS gives +19.5%: the outer fibres see the strain of
// an inner point). What remains is mostly the nodal quadrature, exact only for piecewise
// constant strain: it integrates y^2 over the section as sum of the cell centres' y^2, so the
// bending stiffness is (1 - 1/n^2) of EI with n = 4 phyxels through H, period +3.3%
// (docs/physics.md). The band [0, 5%] keeps that, and fails for the plain gradient, for strain
// without the 1/2 (twice the frequency) or a halved shear term.
TEST(BeamVibration, FreeFreePeriodMatchesTimoshenko) {
  const double error = period_error(true);
  RecordProperty("error", std::to_string(error));
  EXPECT_GT(error, 0.0);
  EXPECT_LT(error, 0.05);
}

// The same beam with the plain first-order MLS gradient everywhere: the bias the second-order
// rows remove (documents that the test above can fail).
TEST(BeamVibration, PlainFirstOrderGradientIsTooSoft) {
  const double error = period_error(false);
  RecordProperty("error", std::to_string(error));
  EXPECT_GT(error, 0.15);
}

}  // namespace
}  // namespace pba

namespace pba {
namespace {

// Clamped by mirrored ghosts: measured +2.7%, the free-free beam's operator error (+2.8%); the
// old clamp of pinned phyxels at rest gave +8.3% (it acts about one spacing behind the wall
// face, docs/physics.md) and fails the band [0, 5%].
TEST(BeamVibration, ClampedPeriodMatchesTimoshenko) {
  const double error = period_error(true, beam::Clamp::Mirrored, /*clamped=*/true);
  RecordProperty("error", std::to_string(error));
  EXPECT_GT(error, 0.0);
  EXPECT_LT(error, 0.05);
}

}  // namespace
}  // namespace pba
