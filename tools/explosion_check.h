// The stress suite's own explosion check, independent of the watchdog (tools/stress_case.cpp
// runs it after every frame): finite state, total energy not above its start by more than half
// the energy scale, every phyxel near the body's centre of mass, and that centre within reach
// of where the case's energy could have carried it. The centre, not each phyxel's start: a body
// squashed flat and released jumps as high as its stored energy allows, which no bound from the
// start speed foresees. Test tooling: not part of the product libraries.
#pragma once

#include <string>

#include "sim/simulator.h"

namespace pba {

class ExplosionCheck {
 public:
  explicit ExplosionCheck(const Simulator& sim);  // at the start of the run
  // Empty when the state is sane, else what is wrong.
  std::string check(const Simulator& sim) const;
  double start_energy() const { return e0_; }
  double energy_scale() const { return scale_; }

 private:
  double e0_ = 0, scale_ = 0;
  double spread_ = 0;  // m, the farthest a phyxel may be from the centre
  double speed_ = 0;   // m/s, the fastest the centre can move on the allowed energy
  Vec3 c0_;
};

}  // namespace pba
