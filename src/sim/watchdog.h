// Frame-level stability checks (the per-substep NaN check lives in the simulator): energy
// growing without a source, and phyxels that stay inverted (det F <= 0). A failure throws a
// SimulationError naming the frame, time, phyxel and quantity.
//
// The energy is kinetic + gravity + elastic (strain, volume, hourglass) + the compressed
// liquid's pressure energy; colliders, contact, damping, plasticity and melting only remove
// energy. The sources the check accounts for: rebases (the elastic energy a reference update
// changes) and stiffness regained by cooling (Simulator::rebase_energy, stiffening_energy).
#pragma once

#include <span>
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
  // Call after each output frame with the frame's deformation gradients, or only their
  // determinants (Simulator::gradient_determinants: 8 B per phyxel instead of 72).
  void check(const Simulator& sim, int frame, const std::vector<Mat3>& gradients);
  void check(const Simulator& sim, int frame, std::span<const double> determinants);

  // Its evolving state (sim/state_archive.h).
  template <class A>
  void state(A& a) {
    a(e0_, scale_, stiffening_, last_stiffness_, inverted_since_);
  }

 private:
  WatchdogSettings s_;
  double e0_ = 0, scale_ = 0;
  double stiffening_ = 0;               // summed over the frames so far (J)
  std::vector<double> last_stiffness_;  // stiffness scales at the last check (heat only)
  std::vector<double> inverted_since_;  // < 0: not inverted
};

}  // namespace pba
