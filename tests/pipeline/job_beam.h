// Clamped beams written as job files (bench/jobs/*.toml), run through the code `pba simulate`
// runs (parse_job -> build_scene -> Simulator) plus a measurement: the static tip deflection by
// dynamic relaxation against Timoshenko's beam, or the period of the free vibration against
// the first-order Timoshenko correction of Euler-Bernoulli. Shared by bench/accuracy_bench.cpp
// and tests/pipeline/job_beam_test.cpp.
//
// The beam is the job's first object: a box of square section (size y = z = H) along x, at most
// rotated about x, held by its first pin box whose +x face (x = 0) is the wall face; the free
// length L runs from there to the box's end.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "../sim/static_cantilever.h"
#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"
#include "util/error.h"

namespace pba::beam {

struct JobBeam {
  double side = 0, length = 0;  // H, L (m)
};

inline JobBeam job_beam(const JobSpec& job) {
  const ObjectSpec& o = job.objects.at(0);
  if (o.shape != ShapeKind::Box || o.size.size() != 3 || o.size[1] != o.size[2] || o.pins.empty() ||
      o.pins[0].max[0] != 0.0 || o.rotation[1] != 0.0 || o.rotation[2] != 0.0)
    throw InputError(job.path + ": not a clamped square beam along x with its wall face at x = 0");
  return {o.size[1], o.position[0] + 0.5 * o.size[0]};
}

// The job with n_h phyxels through the thickness.
inline JobSpec with_thickness_phyxels(JobSpec job, int n_h) {
  job.objects.at(0).phyxel_spacing = job_beam(job).side / n_h;
  return job;
}

// Settings that are not job keys (RestStateSettings) may be changed here; nullptr = none.
using Adjust = std::function<void(SimulationSetup&)>;

struct BeamRun {
  double simulated = 0, reference = 0, reference_eb = 0;  // m (static) or s (period)
  double error() const { return simulated / reference - 1; }
  double error_eb() const { return simulated / reference_eb - 1; }
  bool ok = false;  // settled (static) / fitted (period)
  std::size_t phyxels = 0, substeps = 0;
  double neighbors = 0;  // mean
};

inline Simulator simulator_for(const JobSpec& job, const Adjust& adjust) {
  Scene scene = build_scene(job, false);
  if (adjust) adjust(scene.sim);
  return Simulator(std::move(scene.sim));
}

inline void count(const Simulator& sim, BeamRun& r) {
  r.phyxels = sim.phyxels().size();
  r.substeps = sim.substeps();
  r.neighbors = sim.rest_report().neighbors_mean;
}

// Static deflection of the tip layer along gravity (tests/sim/static_cantilever.h).
inline BeamRun static_tip(const JobSpec& job, const Adjust& adjust = nullptr) {
  const JobBeam b = job_beam(job);
  Simulator sim = simulator_for(job, adjust);
  const MaterialParams m = sim.setup().bodies.at(0).material;
  const Vec3 g(job.simulation.gravity[0], job.simulation.gravity[1], job.simulation.gravity[2]);
  const double spacing = job.objects[0].phyxel_spacing;
  const StaticTip tip = relax_to_static_tip(sim, m, b.side, b.length, spacing, 60, g.normalized());
  BeamRun r;
  r.ok = tip.quarters > 0;
  r.simulated = tip.deflection;
  r.reference = cantilever_deflection(m, b.side, g.norm(), tip.x, b.length);
  r.reference_eb = cantilever_deflection(m, b.side, g.norm(), tip.x, b.length, false);
  count(sim, r);
  return r;
}

// First bending frequency of a clamped beam of square section: Euler-Bernoulli (kL = 1.8751)
// and the first-order Timoshenko correction for shear and rotary inertia,
// omega_T = omega_EB / sqrt(1 + (I/A) k^2 (1 + E / (kappa G))).
inline double first_omega(const MaterialParams& m, double side, double length, bool timoshenko) {
  const double k = 1.87510407 / length, inertia = std::pow(side, 4) / 12, area = side * side;
  const double eb = k * k * std::sqrt(m.young * inertia / (m.density * area));
  if (!timoshenko) return eb;
  const double kappa = 10 * (1 + m.poisson) / (12 + 11 * m.poisson);  // Cowper, square
  return eb / std::sqrt(1 + inertia / area * k * k * (1 + m.young / (kappa * m.mu())));
}

// Least-squares fit y ~ a sin(w t) + b cos(w t) + c over the samples: the w of the smallest
// residual, scanned over [0.6, 1.4] w0 and refined by golden-section search. Higher modes
// (above 6 w0 for a cantilever) are nearly orthogonal to the fit over whole periods, so they
// barely move it, where they shift each zero crossing.
inline double fit_omega(const std::vector<double>& t, const std::vector<double>& y, double w0) {
  auto residual = [&](double w) {
    Eigen::MatrixXd a(t.size(), 3);
    Eigen::VectorXd v(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      a.row(i) << std::sin(w * t[i]), std::cos(w * t[i]), 1.0;
      v[i] = y[i];
    }
    const Eigen::VectorXd c = a.colPivHouseholderQr().solve(v);
    return (a * c - v).squaredNorm();
  };
  double best = 0.6 * w0, best_r = INFINITY;
  for (int i = 0; i <= 160; ++i) {
    const double w = (0.6 + 0.005 * i) * w0, r = residual(w);
    if (r < best_r) best_r = r, best = w;
  }
  double lo = best - 0.005 * w0, hi = best + 0.005 * w0;
  const double phi = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 60; ++it) {
    const double m1 = hi - phi * (hi - lo), m2 = lo + phi * (hi - lo);
    if (residual(m1) < residual(m2))
      hi = m2;
    else
      lo = m1;
  }
  return 0.5 * (lo + hi);
}

// Period of the free vibration from the job's initial state (its velocity and angular
// velocity pluck the beam): the tip's displacement along y sampled 200 times per reference
// period over `periods` periods (advance_to, as frames are), the fitted period.
inline BeamRun vibration_period(const JobSpec& job, double periods = 2.5,
                                const Adjust& adjust = nullptr) {
  const JobBeam b = job_beam(job);
  Simulator sim = simulator_for(job, adjust);
  const MaterialParams m = sim.setup().bodies.at(0).material;
  BeamRun r;
  const double omega_t = first_omega(m, b.side, b.length, true);
  r.reference = 2 * std::numbers::pi / omega_t;
  r.reference_eb = 2 * std::numbers::pi / first_omega(m, b.side, b.length, false);
  const TipProbe tip(sim.phyxels(), b.length, job.objects[0].phyxel_spacing);
  const double sample = r.reference / 200;
  std::vector<double> t = {0}, y = {tip.displacement()};
  for (int i = 1; i <= static_cast<int>(std::lround(200 * periods)); ++i) {
    sim.advance_to(i * sample);
    t.push_back(sim.time());
    y.push_back(tip.displacement());
  }
  const double w = fit_omega(t, y, omega_t);
  r.ok = w > 0.61 * omega_t && w < 1.39 * omega_t;
  r.simulated = 2 * std::numbers::pi / w;
  count(sim, r);
  return r;
}

}  // namespace pba::beam
