// The cases of the stability stress suite: a grid of materials (E, nu) and step sizes, and hard
// scenes (sparse and one-layer-thin sampling, squash flat and release, high-speed impact, large
// rotation, inside-out start). Each group is one function in stress_cases.cpp, listed once in
// the group table there: a new group is a new function and one line in that table.
#pragma once

#include <vector>

#include "tools/stress_case.h"

namespace pba {

// Every case of the suite in report order; `quick` is the short subset the test suite runs.
std::vector<StressCase> stress_cases(bool quick);
// The cases whose largest stable step is searched by bisection (largest_stable_step).
std::vector<StressCase> step_search_cases(bool quick);

// Building blocks for cases (m, s, SI units throughout).
namespace stress {

constexpr double kSpacing = 0.02;  // m between phyxels of every stress body

// A jittered lattice box of nx * ny * nz phyxels, bottom `lift` above the ground y = 0.
BodySetup lattice(int nx, int ny, int nz, double jitter, double lift, unsigned seed);
// A 6 x 6 x 6 (n^3) jittered cube of the given material resting on the ground.
BodySetup cube(double young, double poisson, int n = 6);
// Random velocities of amplitude `strain` times the wave speed: excite every mode, the highest
// (which decides stability) included.
void add_noise(BodySetup& b, double strain, unsigned seed);
// One body over the ground plane y = 0 (friction 0.5, no bounce), with or without gravity.
SimulationSetup on_ground(BodySetup b, bool gravity = true);
StressCase make_case(std::string group, std::string name, SimulationSetup s, double factor = 0.5);
Vec3 centroid(const std::vector<Vec3>& x);

}  // namespace stress
}  // namespace pba
