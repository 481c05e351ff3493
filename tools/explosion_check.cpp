#include "tools/explosion_check.h"

#include <algorithm>
#include <cmath>

#include "tools/stress_case.h"
#include "tools/stress_cases.h"

namespace pba {

ExplosionCheck::ExplosionCheck(const Simulator& sim) {
  const Phyxels& p = sim.phyxels();
  const EnergyReport e = sim.energy();
  e0_ = e.total();
  double mass = 0, extent = 0, lowest = INFINITY;
  c0_ = stress::centroid(p.position);
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass += p.mass[i];
    extent = std::max(extent, (p.position[i] - c0_).norm());
    lowest = std::min(lowest, p.position[i].y());
  }
  const double g = sim.setup().gravity.norm();
  scale_ = e.kinetic + e.internal.total() + mass * g * (2 * extent + std::abs(lowest)) + 1e-9;
  spread_ = 3 * extent + 1.0;
  // The most kinetic energy the energy test allows: the start's energy and its margin, plus
  // the potential energy down to the ground (y = 0), or to the lowest phyxel if that starts
  // lower (strain energy is not negative). All of it in the centre's motion is the fastest
  // that centre can go; free fall past that is the g t^2 / 2 of the reach.
  const double kinetic = e0_ + 0.5 * scale_ - mass * g * std::min(0.0, lowest);
  speed_ = std::sqrt(2 * std::max(kinetic, 0.0) / mass);
}

std::string ExplosionCheck::check(const Simulator& sim) const {
  const Phyxels& p = sim.phyxels();
  const double t = sim.time(), g = sim.setup().gravity.norm();
  const Vec3 c = stress::centroid(p.position);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite())
      return "phyxel " + std::to_string(i) + " non-finite";
    if ((p.position[i] - c).norm() > spread_)
      return "phyxel " + std::to_string(i) + " " +
             format_number("%.3g", (p.position[i] - c).norm()) +
             " m from the body's centre, beyond " + format_number("%.3g", spread_) + " m";
  }
  const double reach = speed_ * t + 0.5 * g * t * t;
  if ((c - c0_).norm() > reach)
    return "the centre of mass moved " + format_number("%.3g", (c - c0_).norm()) +
           " m, beyond the " + format_number("%.3g", reach) + " m its energy allows";
  const double e = sim.energy().total();
  if (!std::isfinite(e)) return "energy non-finite";
  if ((e - e0_) / scale_ > 0.5)
    return "energy grew by " + format_number("%.3g", (e - e0_) / scale_) + " x scale";
  return "";
}

}  // namespace pba
