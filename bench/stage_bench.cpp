// Cost of the plasticity, reference-update and contact stages per phyxel-step, next to the
// elastic force pass, on a jittered-lattice box (16^3 = 4096 phyxels, 1 cm spacing) thrown into
// a stretching motion so that it yields. Variants: elastic only; plastic (no flow); plastic with
// flow (reference updates); two elastic boxes in contact. Also the cost of one rebase of the
// whole body, how often the flow variant rebased, and how often the contact stage rebuilt its
// candidate lists (c.lists) and how many candidate pairs they hold at the end. Plain main:
// prints a table.
//   build/bench/stage_bench [steps] [threads]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "sim/simulator.h"

namespace {

using pba::Vec3;

pba::BodySetup box(int n, Vec3 offset, double v0, unsigned seed) {
  const double a = 0.01;
  pba::BodySetup b;
  b.name = "box" + std::to_string(seed);
  b.material.damping = 0;  // undamped unless the case sets damping
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2 * a, 0.2 * a);
  const double half = 0.5 * n * a;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 x = offset + Vec3((i + 0.5) * a + jitter(rng), (j + 0.5) * a + jitter(rng),
                                     (k + 0.5) * a + jitter(rng));
        b.rest.push_back(x);
        b.velocity.emplace_back(v0 * (x.x() - offset.x() - half) / half, 0, 0);
      }
  b.solid_volume = n * n * n * a * a * a;
  b.material.young = 1e5;
  b.material.poisson = 0.3;
  b.material.volume_stiffness = 1e5;
  return b;
}

enum class Variant { Elastic, Plastic, Flow, Contact };

pba::SimulationSetup setup(Variant v) {
  pba::SimulationSetup s;
  s.gravity = Vec3::Zero();
  pba::BodySetup b = box(16, Vec3::Zero(), 1.0, 1);
  if (v == Variant::Plastic || v == Variant::Flow)
    b.material.plasticity = {0.005, 60.0, 0.3, v == Variant::Flow ? 0.02 : 0.0};
  if (v == Variant::Contact) {
    // Two boxes of half the phyxels each, thrown at each other.
    b = box(13, Vec3::Zero(), 0.0, 1);
    pba::BodySetup c = box(13, Vec3(0.135, 0.02, 0.0), 0.0, 2);
    for (Vec3& u : b.velocity) u = Vec3(1.0, 0, 0);
    for (Vec3& u : c.velocity) u = Vec3(-1.0, 0, 0);
    s.bodies.push_back(std::move(c));
  }
  s.bodies.insert(s.bodies.begin(), std::move(b));
  return s;
}

const char* name(Variant v) {
  switch (v) {
    case Variant::Elastic:
      return "elastic";
    case Variant::Plastic:
      return "plastic";
    case Variant::Flow:
      return "plastic+flow";
    case Variant::Contact:
      return "2 bodies (contact)";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 300;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  omp_set_num_threads(threads);
  std::printf("stage cost in ns per phyxel-step, %d steps, %d thread(s)\n", steps, threads);
  std::printf("%-20s %7s %9s %9s %9s %9s %9s %9s %8s %9s %10s\n", "variant", "phyxels", "elastic",
              "plastic", "contact", "refupd", "damping", "total", "rebases", "c.lists",
              "candidates");
  for (Variant v : {Variant::Elastic, Variant::Plastic, Variant::Flow, Variant::Contact}) {
    pba::Simulator sim(setup(v));
    const double dt = sim.time_step();
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) sim.step(dt);
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double ps = static_cast<double>(steps) * sim.phyxels().size();
    auto stage = [&](const char* s) {
      const auto it = sim.stage_seconds().find(s);
      return it == sim.stage_seconds().end() ? 0.0 : it->second / ps * 1e9;
    };
    const auto* ref = sim.reference_update();
    const auto* contact = sim.contact();
    std::printf("%-20s %7zu %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f %8zu %9zu %10zu\n", name(v),
                sim.phyxels().size(), stage("elastic"), stage("plasticity"), stage("contact"),
                stage("reference_update"), stage("damping"), total / ps * 1e9,
                ref ? ref->rebases() : std::size_t{0}, contact ? contact->rebuilds() : 0,
                contact ? contact->candidate_count() : 0);
    if (v == Variant::Flow) {
      // One forced rebase of the whole body: rest state, reverse adjacency, stable step.
      const auto r0 = std::chrono::steady_clock::now();
      sim.rebase_bodies({1});
      const double r = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      std::printf("  one rebase of %zu phyxels: %.1f ms (= %.1f force passes)\n",
                  sim.phyxels().size(), r * 1e3,
                  r / (stage("elastic") * 1e-9 * sim.phyxels().size()));
    }
  }
  return 0;
}
