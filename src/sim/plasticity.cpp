#include "sim/plasticity.h"

#include <cmath>

#include "sim/continuum.h"

namespace pba {

Plasticity::Plasticity(Phyxels& p, const MaterialTable& materials) {
  const std::size_t n = p.size();
  limits_.yield.resize(n);
  limits_.creep.resize(n);
  limits_.max.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<PlasticityParams>& m = materials[p.body[i]].plasticity;
    limits_.yield[i] = m ? m->yield : 0.0;
    limits_.creep[i] = m ? m->creep : 0.0;
    limits_.max[i] = m ? m->max : 0.0;
  }
  if (p.plastic_strain.size() != n) p.plastic_strain.assign(n, Mat3::Zero());
  solid_yield_ = limits_.yield;
}

void Plasticity::follow_melting(const Phyxels& p) {
  if (p.liquid_fraction.empty()) return;
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    limits_.yield[i] = (1.0 - p.liquid_fraction[i]) * solid_yield_[i];
}

Mat3 Plasticity::flow(const Mat3& strain, const Mat3& plastic, double yield, double creep,
                      double max, double dt, const Mat3& baseline) {
  const Mat3 elastic = strain - plastic;
  const Mat3 dev = elastic - (elastic.trace() / 3.0) * Mat3::Identity();
  const double n = dev.norm();
  Mat3 ep = plastic;
  if (n > yield) ep += (-std::expm1(-creep * dt)) * (1.0 - yield / n) * dev;
  const Mat3 grown = ep - baseline;
  const double len = grown.norm();
  if (len > max) ep = baseline + grown * (max / len);
  return ep;
}

void Plasticity::update(Phyxels& p, const std::vector<Mat3>& f, double dt,
                        const std::vector<Mat3>& baseline) const {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (limits_.creep[i] <= 0 || p.pinned[i]) continue;
    const Mat3 b = baseline.empty() ? Mat3::Zero() : baseline[i];
    p.plastic_strain[i] = flow(green_strain(f[i]), p.plastic_strain[i], limits_.yield[i],
                               limits_.creep[i], limits_.max[i], dt, b);
  }
}

}  // namespace pba
