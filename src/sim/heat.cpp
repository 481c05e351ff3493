#include "sim/heat.h"

#include <cmath>
#include <numbers>

#include "sim/deterministic_sum.h"
#include "sim/kernel.h"
#include "util/error.h"

namespace pba {

namespace {
using Index = std::ptrdiff_t;

// Substeps use this fraction of the explicit bound C_i / sum_j K_ij.
constexpr double kDiffusionSafety = 0.5;
// A phyxel touches a collider within this multiple of its contact radius (the collider stage
// keeps it at one radius).
constexpr double kTouch = 1.5;
// max_interval(): this fraction of the fastest rate's time constant.
constexpr double kIntervalFraction = 0.25;

// -w'(r)/r of the poly6 kernel: 6 c (h^2 - r^2)^2 (positive, smooth at r = 0).
double poly6_minus_derivative_over_r(double r2, double h) {
  const double t = h * h - r2;
  return t > 0 ? 6.0 * poly6_constant(h) * t * t : 0.0;
}
}  // namespace

Heat::Heat(Phyxels& p, const Neighborhoods& rest, const SimulationSetup& setup,
           std::span<const double> contact_radius)
    : air_temperature_(setup.air_temperature),
      air_heat_transfer_(setup.air_heat_transfer),
      rest_(rest) {
  for (const ColliderHeat& c : setup.collider_heat) {
    if (c.collider >= setup.colliders.size()) throw InternalError("heat: collider out of range");
    colliders_.push_back(setup.colliders[c.collider]);
    collider_heat_.push_back(c);
  }
  const std::size_t n = p.size();
  conductivity_.assign(n, 0.0);
  capacity_.assign(n, 0.0);
  p.temperature.assign(n, setup.air_temperature);
  for (const BodySetup& b : setup.bodies) {
    melting_.push_back(b.melting);
    melts_ |= b.melting.has_value();
  }
  for (std::size_t i = 0; i < n; ++i) {
    const BodySetup& b = setup.bodies[p.body[i]];
    if (b.thermal) {
      conductivity_[i] = b.thermal->conductivity;
      capacity_[i] = p.mass[i] * b.thermal->heat_capacity;
      p.temperature[i] = b.thermal->temperature;
    }
  }
  touch_radius_.assign(contact_radius.begin(), contact_radius.end());
  for (double& r : touch_radius_) r *= kTouch;
  p.liquid_fraction.assign(n, 0.0);
  p.stiffness_scale.assign(n, 1.0);
  update_phase(p);
}

void Heat::step(Phyxels& p, const SphNeighbors& nb, double dt) {
  ++steps_;
  const double rate = std::max(diffuse(p, nb, dt), exchange_air(p, nb, dt));
  max_interval_ = rate > 0 ? kIntervalFraction / rate : INFINITY;
  if (!melts_) return;
  liquid_before_ = p.liquid_fraction;
  update_phase(p);
  phase_lag_ = 0;
  const Index n = static_cast<Index>(p.size());
  double change = 0;  // max_i |d phi_i| since the last step
#pragma omp parallel for schedule(static) reduction(max : change)
  for (Index i = 0; i < n; ++i)
    change = std::max(change, std::abs(p.liquid_fraction[i] - liquid_before_[i]));
  if (change > 0) max_interval_ = std::min(max_interval_, dt * kLiquidFractionPerStep / change);
}

void Heat::touch_colliders(Phyxels& p, double dt) {
  if (colliders_.empty()) return;
  const Index n = static_cast<Index>(p.size());
  double lag = phase_lag_;
#pragma omp parallel for schedule(static) reduction(max : lag)
  for (Index i = 0; i < n; ++i) {
    if (capacity_[i] <= 0) continue;
    double t = p.temperature[i];
    bool touched = false;
    for (std::size_t c = 0; c < colliders_.size(); ++c) {
      Vec3 outward;
      if (colliders_[c].distance(p.position[i], &outward) > touch_radius_[i]) continue;
      const double area = std::cbrt(p.volume[i]) * std::cbrt(p.volume[i]);
      const double tc = collider_heat_[c].temperature;
      t = tc + (t - tc) * std::exp(-collider_heat_[c].heat_transfer * area * dt / capacity_[i]);
      touched = true;
    }
    p.temperature[i] = t;
    if (const std::optional<MeltingParams>& m = melting_[p.body[i]]; touched && m)
      lag = std::max(lag, std::abs(m->liquid_fraction(t) - p.liquid_fraction[i]));
  }
  phase_lag_ = lag;
}

double Heat::diffuse(Phyxels& p, const SphNeighbors& nb, double dt) {
  const NeighborList& l = nb.list();
  const Index n = static_cast<Index>(p.size());
  edge_k_.resize(l.edge_count());
  flux_.resize(n);
  // K_ij is written with commutative operations only, so it is bit-identical to K_ji.
  double rate = 0;  // max_i sum_j K_ij / C_i
#pragma omp parallel for schedule(static) reduction(max : rate)
  for (Index i = 0; i < n; ++i) {
    double sum = 0;
    for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e) {
      const std::size_t j = l.index[e];
      const double ki = conductivity_[i], kj = conductivity_[j];
      const double kij = ki + kj > 0 ? 2.0 * (ki * kj) / (ki + kj) : 0.0;
      const double r2 = (p.position[j] - p.position[i]).squaredNorm();
      const double k = (p.volume[i] * p.volume[j]) * 2.0 * kij *
                       poly6_minus_derivative_over_r(r2, nb.pair_support(i, j));
      edge_k_[e] = k;
      sum += k;
    }
    if (capacity_[i] > 0) rate = std::max(rate, sum / capacity_[i]);
  }
  if (!(rate > 0)) return 0;
  const long sub = std::max(1L, static_cast<long>(std::ceil(dt * rate / kDiffusionSafety)));
  const double h = dt / static_cast<double>(sub);
  for (long s = 0; s < sub; ++s) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      double q = 0;
      const double ti = p.temperature[i];
      for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e)
        q += edge_k_[e] * (p.temperature[l.index[e]] - ti);
      flux_[i] = q;
    }
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
      if (capacity_[i] > 0) p.temperature[i] += h * flux_[i] / capacity_[i];
  }
  substeps_ += static_cast<std::size_t>(sub);
  return rate;
}

double Heat::exchange_air(Phyxels& p, const SphNeighbors& nb, double dt) {
  if (!(air_heat_transfer_ > 0)) return 0;
  const NeighborList& l = nb.list();
  const Index n = static_cast<Index>(p.size());
  double fastest = 0;
#pragma omp parallel for schedule(static) reduction(max : fastest)
  for (Index i = 0; i < n; ++i) {
    if (capacity_[i] <= 0) continue;
    // Colour-field gradient sum_j V_j grad w_ij = -sum_j V_j (-w'/r) (x_i - x_j).
    Vec3 g = Vec3::Zero();
    for (std::uint32_t e = l.offset[i]; e < l.offset[i + 1]; ++e) {
      const std::size_t j = l.index[e];
      const Vec3 d = p.position[i] - p.position[j];
      g -= p.volume[j] * poly6_minus_derivative_over_r(d.squaredNorm(), nb.pair_support(i, j)) * d;
    }
    const double rate = air_heat_transfer_ * (p.volume[i] * g.norm()) / capacity_[i];
    const double ta = air_temperature_;
    p.temperature[i] = ta + (p.temperature[i] - ta) * std::exp(-rate * dt);
    fastest = std::max(fastest, rate);
  }
  return fastest;
}

void Heat::update_phase(Phyxels& p) {
  if (!melts_) return;
  const Index n = static_cast<Index>(p.size());
  own_scale_.resize(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const std::optional<MeltingParams>& m = melting_[p.body[i]];
    // Reversible: a melting body is rebased while its liquid flows (sim/reference_update.h), so
    // a liquid that cools solidifies in the shape it has flowed into, not its old one.
    const double phi = m ? m->liquid_fraction(p.temperature[i]) : 0.0;
    p.liquid_fraction[i] = phi;
    const double solid = (1.0 - phi) * (1.0 - phi) * (1.0 - phi);
    own_scale_[i] = m ? m->liquid_stiffness + (1.0 - m->liquid_stiffness) * solid : 1.0;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const std::uint32_t b = rest_.offset[i], e = rest_.offset[i + 1];
    double sum = 0;
    for (std::uint32_t k = b; k < e; ++k) sum += own_scale_[rest_.index[k]];
    p.stiffness_scale[i] = own_scale_[i] * (e > b ? sum / (e - b) : 1.0);
  }
}

double Heat::heat_energy(const Phyxels& p) const {
  return deterministic_sum<double>(p.size(),
                                   [&](std::size_t i) { return capacity_[i] * p.temperature[i]; });
}

}  // namespace pba
