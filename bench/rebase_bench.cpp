// Cost of one rebase of a box (20^3 = 8000 phyxels, 1 cm spacing) against the fraction of its
// phyxels whose rest state changed: a slab of that fraction of the box is sheared by 5 % (the
// flow), and the whole box moved rigidly. Per fraction: the rows the rebase searched anew, the
// reference update's own time (ReferenceUpdate::rebase: carried strain, rest state, records)
// with the rows kept (RestStateSettings::rebase_keep, the default) and with every row rebuilt
// (rebase_keep = 0, as before), and the whole Simulator::rebase_bodies (which also re-measures
// the stable step over 20 force passes and evaluates the energy twice). Best of `repeats`.
//   build/bench/rebase_bench [repeats] [threads]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "sim/simulator.h"

namespace {

using pba::Vec3;

pba::SimulationSetup box(int n) {
  const double a = 0.01;
  pba::BodySetup b;
  b.name = "box";
  b.material.damping = 0;
  b.material.young = 1e5;
  b.material.plasticity = pba::PlasticityParams{0.005, 60.0, 0.3, 0.02};
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-0.2 * a, 0.2 * a);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        b.rest.emplace_back((i + 0.5) * a + jitter(rng), (j + 0.5) * a + jitter(rng),
                            (k + 0.5) * a + jitter(rng));
  b.solid_volume = n * n * n * a * a * a;
  pba::SimulationSetup s;
  s.gravity = Vec3::Zero();
  s.bodies.push_back(std::move(b));
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  omp_set_num_threads(argc > 2 ? std::atoi(argv[2]) : 1);
  const pba::SimulationSetup setup = box(20);
  std::printf("%8s %12s %12s %12s %14s\n", "changed", "rows rebuilt", "refupd ms", "full ms",
              "rebase_bodies");
  for (const double fraction : {0.0, 0.05, 0.1, 0.25, 0.5, 1.0}) {
    double kept = INFINITY, full = INFINITY, whole = INFINITY;
    std::size_t rebuilt = 0;
    for (int r = 0; r < repeats; ++r) {
      pba::Simulator sim(setup);
      pba::Phyxels& p = sim.mutable_phyxels();
      const double cut = 0.2 * fraction;  // the slab x < cut
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3& x = p.rest[i];
        p.position[i] = x + Vec3(0.003, -0.002, 0.001);
        if (x.x() < cut) p.position[i].y() += 0.05 * (cut - x.x());
      }
      const std::vector<pba::Mat3> f = sim.deformation_gradients();
      const pba::MaterialTable materials = {setup.bodies[0].material};
      for (const double keep : {setup.rest.rebase_keep, 0.0}) {
        pba::Phyxels q = sim.phyxels();
        pba::Neighborhoods nb = sim.neighborhoods();
        pba::ReferenceUpdate ref(q, materials, sim.body_begin());
        pba::RestStateSettings s = setup.rest;
        s.rebase_keep = keep;
        const auto t0 = std::chrono::steady_clock::now();
        ref.rebase(q, nb, {1}, f, {setup.bodies[0].neighbors}, s, 0.0);
        (keep > 0 ? kept : full) = std::min(keep > 0 ? kept : full, seconds_since(t0));
        if (keep > 0) rebuilt = ref.phyxels_rebuilt();
      }
      const auto t0 = std::chrono::steady_clock::now();
      sim.rebase_bodies({1});
      whole = std::min(whole, seconds_since(t0));
    }
    std::printf("%8.2f %12zu %12.1f %12.1f %14.1f\n", fraction, rebuilt, kept * 1e3, full * 1e3,
                whole * 1e3);
  }
  return 0;
}
