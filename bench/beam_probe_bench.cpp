// Quick accuracy probe for the simulator's gradient/rest-state choices (not a benchmark of
// record; bench/accuracy is): a square beam of side H = 0.05 m, n_h phyxels through H, on an
// unjittered lattice.
//   static  : clamped cantilever (free length 8 H, 3 clamp layers behind the root) under
//             gravity, settled by dynamic relaxation (tests/sim/static_cantilever.h, the same
//             relaxation as the test and bench/accuracy); tip deflection against Timoshenko.
//   clamped : the same beam without gravity, plucked in its first bending mode; period against
//             a Timoshenko-beam finite-element reference (shear and rotary inertia included).
//   free    : a free-free beam of length 8 H (no clamp at all): isolates bulk and surface errors
//             from the clamp's.
// Usage: bench_beam_probe MODE N_H [support_factor] [second_order 0|1]
// Environment: PROBE_CLAMP=pinned (pinned phyxels at rest instead of mirrored ghosts),
// PROBE_EIGEN_RATIO, PROBE_MAX_STIFFNESS, PROBE_MIN_BIAS (second-order row thresholds).
// Prints one line: mode n_h phyxels neighbours steps wall_s simulated reference error.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../tests/sim/static_cantilever.h"
#include "../tests/sim/timoshenko_beam.h"
#include "sim/simulator.h"

namespace {

using pba::Vec3;

constexpr double kH = 0.05, kE = 1e8, kNu = 0.3, kRho = 1000;

struct Beam {
  pba::SimulationSetup setup;
  double length = 0;
};

Beam make_beam(int n_h, bool clamped, double support_factor, bool second_order, bool gravity) {
  const double a = kH / n_h;
  const char* clamp_env = std::getenv("PROBE_CLAMP");
  const pba::beam::Clamp clamp = clamp_env && std::string(clamp_env) == "pinned"
                                     ? pba::beam::Clamp::Pinned
                                     : pba::beam::Clamp::Mirrored;
  pba::BodySetup b = pba::beam::clamped_beam(8 * n_h, clamped ? 3 : 0, n_h, a, clamp, -0.5 * kH);
  b.material.young = kE;
  b.material.poisson = kNu;
  b.material.density = kRho;
  Beam beam;
  beam.setup.bodies.push_back(b);
  beam.setup.gravity = gravity ? Vec3(0, -9.81, 0) : Vec3::Zero();
  beam.setup.rest.support_factor = support_factor;
  beam.setup.rest.second_order = second_order;
  if (const char* r = std::getenv("PROBE_EIGEN_RATIO"))
    beam.setup.rest.second_order_min_eigen_ratio = std::atof(r);
  if (const char* r = std::getenv("PROBE_MAX_STIFFNESS"))
    beam.setup.rest.second_order_max_stiffness = std::atof(r);
  if (const char* r = std::getenv("PROBE_MIN_BIAS"))
    beam.setup.rest.second_order_min_bias = std::atof(r);
  beam.setup.cfl = 0.9;
  beam.length = 8 * kH;
  return beam;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s static|clamped|free N_H [support] [second_order]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  const int n_h = std::atoi(argv[2]);
  const double support = argc > 3 ? std::atof(argv[3]) : 1.5;
  const bool second = argc > 4 ? std::atoi(argv[4]) != 0 : true;
  const bool clamped = mode != "free";
  Beam beam = make_beam(n_h, clamped, support, second, mode == "static");
  const double t0 = now();
  pba::Simulator sim(beam.setup);
  if (std::getenv("PROBE_PINNED_NO_ENERGY"))
    for (std::size_t i = 0; i < sim.phyxels().size(); ++i)
      if (sim.phyxels().pinned[i]) sim.mutable_phyxels().volume[i] = 0;
  const double length = beam.length, a = kH / n_h;
  const pba::beam::TipProbe tip(sim.phyxels(), length, a);
  const auto tip_y = [&] { return tip.displacement(); };
  const double dt = sim.time_step();
  double simulated = 0, reference = 0;
  long steps = 0;

  if (mode == "static") {
    pba::MaterialParams m;
    m.young = kE, m.poisson = kNu, m.density = kRho;
    const pba::beam::StaticTip r = pba::beam::relax_to_static_tip(sim, m, kH, length, a, 60);
    simulated = r.deflection;
    reference = pba::beam::cantilever_deflection(m, kH, 9.81, r.x, length);
    steps = static_cast<long>(sim.substeps());
  } else {
    // Pluck: velocity along the reference mode shape, amplitude 1e-3 L.
    std::vector<double> xs;
    for (std::size_t i = 0; i < sim.phyxels().size(); ++i) xs.push_back(sim.phyxels().rest[i].x());
    const pba::test::BeamMode ref =
        pba::test::timoshenko_first_mode(length, kH, kE, kNu, kRho, clamped, xs);
    const double omega = ref.omega;
    const std::vector<double>& w = ref.w;
    double wmax = 0;
    for (std::size_t i : tip.index) wmax += w[i] / tip.index.size();
    pba::Phyxels& p = sim.mutable_phyxels();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.pinned[i]) p.velocity[i] = Vec3(0, 1e-3 * length * omega * w[i] / wmax, 0);
    const double period = 2 * M_PI / omega;
    const long total = static_cast<long>(std::ceil(2.6 * period / dt));
    std::vector<double> crossings;
    double prev = 0;
    for (long k = 1; k <= total; ++k, ++steps) {
      sim.step(dt);
      const double y = tip_y();
      if (k * dt > 0.25 * period && (prev < 0) != (y < 0))
        crossings.push_back((k - 1) * dt + dt * prev / (prev - y));
      prev = y;
    }
    reference = period;
    simulated = crossings.size() >= 2
                    ? 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1)
                    : NAN;
  }
  const double wall = now() - t0;
  std::printf(
      "%s n_h %d support %.2f second %d (%zu rows) dt %.3e phyxels %zu neighbours %.1f steps %ld "
      "wall %.1f s "
      "simulated %.6e reference %.6e error %+.2f%%\n",
      mode.c_str(), n_h, support, second ? 1 : 0, sim.rest_report().second_order, dt,
      sim.phyxels().size(), sim.rest_report().neighbors_mean, steps, wall, simulated, reference,
      100 * (simulated / reference - 1));
  return 0;
}
