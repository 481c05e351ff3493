// Frame-level stability checks (the per-substep NaN check lives in the simulator): energy
// growing without a source, and phyxels that stay inverted (det F <= 0). A failure throws a
// SimulationError naming the frame, time, phyxel and quantity.
#pragma once

#include <vector>

#include "sim/simulator.h"

namespace pba {

struct WatchdogSettings {
  double energy_growth = 0.25;     // allowed rise of total energy, as a fraction of its scale
  double inversion_seconds = 1.0;  // a phyxel inverted this long stops the run
};

class Watchdog {
 public:
  Watchdog(const Simulator& sim, WatchdogSettings s = {});
  // Call after each output frame with the frame's deformation gradients.
  void check(const Simulator& sim, int frame, const std::vector<Mat3>& gradients);

 private:
  WatchdogSettings s_;
  double e0_ = 0, scale_ = 0;
  std::vector<double> inverted_since_;  // < 0: not inverted
};

}  // namespace pba
