#include "sim/watchdog.h"

#include <cmath>
#include <sstream>

#include "util/error.h"

namespace pba {

Watchdog::Watchdog(const Simulator& sim, WatchdogSettings s) : s_(s) {
  const Phyxels& p = sim.phyxels();
  const EnergyReport e = sim.energy();
  e0_ = e.total();
  // Scale: the energies a passive scene can trade between them (motion, strain, falling
  // across its own extent and down to the colliders), so a small scene is not judged by noise.
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  double mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
    mass += p.mass[i];
  }
  const double extent = p.size() ? (hi - lo).norm() + std::abs(lo.y()) : 0.0;
  scale_ = e.kinetic + e.internal.total() + mass * sim.setup().gravity.norm() * extent + 1e-9;
  inverted_since_.assign(p.size(), -1.0);
  last_stiffness_ = p.stiffness_scale;
}

namespace {
// The phyxel with the largest kinetic energy: where an instability shows first.
std::size_t fastest_phyxel(const Phyxels& p) {
  std::size_t best = 0;
  double top = -1;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (const double k = p.mass[i] * p.velocity[i].squaredNorm(); !(k <= top)) top = k, best = i;
  return best;
}
}  // namespace

void Watchdog::check(const Simulator& sim, int frame, const std::vector<Mat3>& gradients) {
  std::vector<double> det(gradients.size());
  for (std::size_t i = 0; i < gradients.size(); ++i) det[i] = gradients[i].determinant();
  check(sim, frame, det);
}

void Watchdog::check(const Simulator& sim, int frame, std::span<const double> determinants) {
  const double t = sim.time();
  const Phyxels& p = sim.phyxels();
  const EnergyReport e = sim.energy();
  stiffening_ += sim.stiffening_energy(last_stiffness_);
  last_stiffness_ = p.stiffness_scale;
  const double sources = sim.rebase_energy() + stiffening_;
  if (!std::isfinite(e.total()) || e.total() - e0_ - sources > s_.energy_growth * scale_) {
    const std::size_t i = fastest_phyxel(p);
    std::ostringstream m;
    m << "simulation became unstable at frame " << frame << " (t = " << t
      << " s): total energy grew from " << e0_ << " J to " << e.total() << " J (kinetic "
      << e.kinetic << ", elastic " << e.internal.total();
    if (e.pressure != 0) m << ", liquid pressure " << e.pressure;
    m << "; sources " << sources << " J); fastest phyxel " << i << " of object '"
      << sim.setup().bodies[p.body[i]].name << "' moves at " << p.velocity[i].norm()
      << " m/s; try a smaller cfl or time_step";
    throw SimulationError(m.str());
  }
  const std::vector<double>& stiffness = sim.phyxels().stiffness_scale;
  for (std::size_t i = 0; i < determinants.size(); ++i) {
    const double det = determinants[i];
    // A (mostly) melted phyxel has no elastic shape left: its F against the old rest state
    // means nothing.
    const bool liquid = !stiffness.empty() && stiffness[i] < 0.5;
    if (det > 0 || liquid) {
      inverted_since_[i] = -1;
      continue;
    }
    if (inverted_since_[i] < 0) inverted_since_[i] = t;
    if (t - inverted_since_[i] >= s_.inversion_seconds) {
      std::ostringstream m;
      m << "simulation failed at frame " << frame << " (t = " << t << " s): phyxel " << i
        << " of object '" << sim.setup().bodies[p.body[i]].name
        << "' has stayed inverted (det F = " << det << ") for " << t - inverted_since_[i]
        << " s; model = \"neo_hookean\" (or volume_stiffness) pushes inverted phyxels back";
      throw SimulationError(m.str());
    }
  }
}

}  // namespace pba
