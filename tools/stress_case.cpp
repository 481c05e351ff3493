#include "tools/stress_case.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "sim/simulator.h"
#include "sim/watchdog.h"
#include "tools/explosion_check.h"
#include "tools/stress_cases.h"
#include "util/error.h"

namespace pba {

namespace {

using Clock = std::chrono::steady_clock;

double cfl_formula_step(const Simulator& sim) {
  const Phyxels& p = sim.phyxels();
  double dt = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    dt = std::min(dt, p.mean_spacing[i] / sim.setup().bodies[p.body[i]].material.wave_speed());
  return dt;
}

}  // namespace

std::string format_number(const char* format, double x) {
  char b[64];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

const char* to_string(StressOutcome o) {
  switch (o) {
    case StressOutcome::Stable:
      return "stable";
    case StressOutcome::Stopped:
      return "stopped";
    case StressOutcome::Exploded:
      return "EXPLODED";
  }
  return "?";
}

StressResult run_stress_case(const StressCase& c) {
  const auto t0 = Clock::now();
  StressResult r;
  r.group = c.group;
  r.name = c.name;
  r.step_factor = c.step_factor;
  r.young = c.setup.bodies.at(0).material.young;
  r.poisson = c.setup.bodies[0].material.poisson;
  r.damping = c.setup.bodies[0].material.damping;
  r.hourglass = c.setup.bodies[0].material.hourglass;
  SimulationSetup s = c.setup;
  s.cfl = c.step_factor;
  try {
    Simulator sim(s);
    if (!c.start.empty()) sim.mutable_phyxels().position = c.start;
    r.phyxels = sim.phyxels().size();
    r.time_step = sim.time_step();
    r.cfl_formula = cfl_formula_step(sim);
    r.stable_limit = sim.omega_max() > 0 ? 2 / sim.omega_max() : INFINITY;
    const ExplosionCheck check(sim);
    try {
      Watchdog watchdog(sim);
      const double frame = 50 * sim.time_step();
      const double end = std::min(c.max_time, c.max_substeps * sim.time_step());
      const int frames = std::max(1, static_cast<int>(std::ceil(end / frame - 1e-9)));
      for (int k = 1; k <= frames; ++k) {
        sim.advance_to(std::min(end, k * frame));
        watchdog.check(sim, k, sim.deformation_gradients());
        if (const std::string bad = check.check(sim); !bad.empty()) {
          r.outcome = StressOutcome::Exploded;
          r.message =
              "missed by the watchdog at t = " + format_number("%.4g", sim.time()) + " s: " + bad;
          break;
        }
      }
    } catch (const SimulationError& e) {
      r.outcome = StressOutcome::Stopped;
      r.message = e.what();
    }
    r.substeps = sim.substeps();
    r.sim_time = sim.time();
    const double e = sim.energy().total();
    r.energy_change = std::isfinite(e) ? (e - check.start_energy()) / check.energy_scale() : NAN;
  } catch (const SimulationError& e) {
    r.outcome = StressOutcome::Stopped;
    r.message = e.what();
  } catch (const InputError& e) {
    r.outcome = StressOutcome::Stopped;
    r.message = std::string("rejected: ") + e.what();
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

StepSearch largest_stable_step(const StressCase& base, int iterations) {
  StepSearch out;
  out.name = base.name;
  out.young = base.setup.bodies[0].material.young;
  out.poisson = base.setup.bodies[0].material.poisson;
  {
    SimulationSetup s = base.setup;
    Simulator sim(s);  // default cfl 0.5: the step a job gets
    out.default_step = sim.time_step();
    out.cfl_formula = cfl_formula_step(sim);
    out.stable_limit = 2 / sim.omega_max();
  }
  const auto stable = [&](double dt) {
    StressCase c = base;
    c.setup.time_step = dt;
    c.step_factor = 1e9;  // the simulator's own limit off: the user step is taken as given
    return run_stress_case(c).outcome == StressOutcome::Stable;
  };
  // Bracket around the smaller of the two estimates (thin sheets: 2 / omega is far below r / c).
  const double guess = std::min(out.cfl_formula, out.stable_limit);
  double lo = 0.25 * guess, hi = 4 * guess;
  if (!stable(lo)) return out;  // largest_stable = 0: not even a quarter is stable
  if (stable(hi)) {
    out.largest_stable = hi;
    return out;
  }
  for (int k = 0; k < iterations; ++k) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  out.largest_stable = lo;
  return out;
}

}  // namespace pba
