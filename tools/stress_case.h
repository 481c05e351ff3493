// One case of the stability stress suite (`pba stress`, docs/stability.md) and how it is run:
// the simulator on a setup, sorted into stable, stopped by the watchdog with a SimulationError,
// or exploded (non-finite, energy or positions blown up without the watchdog stopping it),
// judged by a check of its own. Test tooling: not part of the product libraries.
#pragma once

#include <string>
#include <vector>

#include "sim/simulation_setup.h"

namespace pba {

struct StressCase {
  std::string group;  // "grid", "sparse", "thin", "squash", "impact", "rotation", ...
  std::string name;
  SimulationSetup setup;
  double step_factor = 0.5;  // setup.cfl: fraction of the simulator's own step limit
  int max_substeps = 2000;
  double max_time = 1.5;    // s of simulated time, whichever comes first
  std::vector<Vec3> start;  // initial positions when they differ from rest (empty = rest)
};

enum class StressOutcome { Stable, Stopped, Exploded };
const char* to_string(StressOutcome o);

struct StressResult {
  std::string group, name;
  StressOutcome outcome = StressOutcome::Stable;
  std::string message;  // the watchdog's message, or what the independent check found
  std::size_t phyxels = 0, substeps = 0;
  double young = 0, poisson = 0;
  double damping = 0, hourglass = 0;  // the first body's material (s, times E)
  double step_factor = 0;
  double time_step = 0;      // s, the step the simulator chose at the start
  double cfl_formula = 0;    // s, min r_bar / c (CFL formula with C = 1)
  double stable_limit = 0;   // s, 2 / omega_max measured at rest
  double sim_time = 0;       // s reached
  double energy_change = 0;  // (E_end - E_0) / energy scale
  double wall_s = 0;
};

StressResult run_stress_case(const StressCase& c);

// Largest time step (s) at which `c` runs stable, by bisection on a log scale between 1/4 and
// 4 times the smaller of the CFL formula step and 2 / omega_max, with the simulator's own limit
// switched off (the user's time_step taken as given).
struct StepSearch {
  std::string name;
  double young = 0, poisson = 0;
  double cfl_formula = 0, stable_limit = 0, default_step = 0;
  double largest_stable = 0;
};
StepSearch largest_stable_step(const StressCase& c, int iterations);

// printf-style formatting of one number (case names and report cells).
std::string format_number(const char* format, double x);

}  // namespace pba
