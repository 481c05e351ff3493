// Accuracy against run time (issue 6): the static cantilever under gravity against
// Euler-Bernoulli and Timoshenko beam theory over several spacings, the oscillating plate of
// Gray, Monaghan & Swift 2001 (3D: a clamped square-section beam plucked in its first mode)
// against the analytic period, the convergence order fitted from the spacings, and sweeps of
// neighbour count, support factor, time step (fraction of the step limit), volume stiffness
// and hourglass control. Writes one CSV row per run; scripts/plots draws error against wall
// time. Usage: accuracy_bench [--quick] [-o DIR] [--threads N] [--only cantilever|plate|sweeps]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "../tests/sim/static_cantilever.h"
#include "sim/simulator.h"

namespace pba {
namespace {

using Clock = std::chrono::steady_clock;

// What a run varies; defaults are the simulator's (a job's) defaults.
struct Settings {
  int n_h = 6;                  // phyxels through the thickness
  int neighbors = 16;           // target neighbour count
  double support_factor = 1.5;  // h = factor * r_bar
  double cfl = 0.9;             // fraction of the step limit (the quasi-static cantilever)
  double volume_stiffness = 0;  // times E
  double hourglass = 0;
  beam::Clamp clamp = beam::Clamp::Mirrored;  // how the root is held (sim/clamp_mirror.h)
};

struct Row {
  std::string case_name, sweep;
  double value = 0;
  Settings s;
  double spacing = 0;
  std::size_t phyxels = 0, substeps = 0;
  double neighbors = 0, wall_s = 0;
  double simulated = 0, reference = 0, error = 0;  // error vs the primary reference (Timoshenko)
  double reference_eb = 0, error_eb = 0;           // vs Euler-Bernoulli
  bool ok = true;
};

SimulationSetup setup_for(BodySetup b, const Settings& s, Vec3 gravity) {
  b.neighbors = s.neighbors;
  b.material.volume_stiffness = s.volume_stiffness * b.material.young;
  b.material.hourglass = s.hourglass;
  SimulationSetup setup;
  setup.bodies.push_back(std::move(b));
  setup.gravity = gravity;
  setup.rest.support_factor = s.support_factor;
  setup.cfl = s.cfl;
  return setup;
}

// Static cantilever (as tests/sim/cantilever_test.cpp): free length L = 8 H, square H x H
// section, E = 1e8, nu = 0.3, rho = 1000, 3 clamp layers behind the root (mirrored ghosts or
// pinned at rest, Settings::clamp); settled by dynamic
// relaxation (velocity damping about critical for the first mode) until the tip moves less
// than 1e-4 of its deflection per quarter period.
Row cantilever(const Settings& s) {
  const auto t0 = Clock::now();
  const double h_beam = 0.05, length = 8 * h_beam, a = h_beam / s.n_h;
  BodySetup b = beam::clamped_beam(8 * s.n_h, 3, s.n_h, a, s.clamp);
  b.material.young = 1e8;
  b.material.poisson = 0.3;
  b.material.density = 1000;
  const MaterialParams m = b.material;
  const double g = 9.81;
  Simulator sim(setup_for(std::move(b), s, Vec3(0, -g, 0)));
  const beam::StaticTip tip = beam::relax_to_static_tip(sim, m, h_beam, length, a, 60);
  Row r;
  r.ok = tip.quarters > 0;
  const double last = tip.deflection;
  r.reference_eb = beam::cantilever_deflection(m, h_beam, g, tip.x, length, false);
  r.reference = beam::cantilever_deflection(m, h_beam, g, tip.x, length);
  r.case_name = "cantilever";
  r.s = s;
  r.spacing = a;
  r.simulated = last;
  r.error = last / r.reference - 1;
  r.error_eb = last / r.reference_eb - 1;
  r.phyxels = sim.phyxels().size();
  r.neighbors = sim.rest_report().neighbors_mean;
  r.substeps = sim.substeps();
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

// Oscillating plate (Gray, Monaghan & Swift 2001; peers.md 2.2) in 3D: free length L = 0.2,
// thickness H = 0.02, width H (square section), rho = 1000, E = 2e6, nu = 0.3975, clamped by 3
// layers (the paper's L/4 deep clamp: layers beyond the kernel support change nothing);
// initial velocity of the first bending mode, kL = 1.875,
//   v_y = V_f c0 [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q,
// with V_f = 0.005 (tip amplitude about 3% of L: small deflection, unlike the 2001 paper's
// 0.05). No gravity. The period is measured from the tip's zero crossings over 2.5 periods.
// Reference: Euler-Bernoulli omega^2 = E I k^4 / (rho A), and Timoshenko's first-order
// correction for shear and rotary inertia, omega_T = omega_EB / sqrt(1 + r^2 k^2 (1 + E / (kappa
// G))).
Row plate(const Settings& s) {
  const auto t0 = Clock::now();
  const double length = 0.2, h = 0.02, a = h / s.n_h;
  const int free_layers = static_cast<int>(std::lround(length / a));
  BodySetup b = beam::clamped_beam(free_layers, 3, s.n_h, a, s.clamp, -0.5 * h);  // centre y = 0
  b.material.young = 2e6;
  b.material.poisson = 0.3975;
  b.material.density = 1000;
  const MaterialParams m = b.material;
  const double kl = 1.875, k = kl / length;
  const double mm = std::sin(kl) + std::sinh(kl), nn = std::cos(kl) + std::cosh(kl);
  const double qq = 2 * (std::cos(kl) * std::sinh(kl) - std::sin(kl) * std::cosh(kl));
  const double c0 = std::sqrt(m.young / (3 * (1 - 2 * m.poisson) * m.density));  // bulk sound speed
  const double vf = 0.005;
  for (const Vec3& x : b.rest) {
    const double kx = k * std::max(0.0, x.x());
    const double shape =
        (mm * (std::cos(kx) - std::cosh(kx)) - nn * (std::sin(kx) - std::sinh(kx))) / qq;
    b.velocity.push_back(Vec3(0, vf * c0 * shape, 0));
  }
  Settings plate_settings = s;
  Simulator sim(setup_for(std::move(b), plate_settings, Vec3::Zero()));

  const double inertia = std::pow(h, 4) / 12, area = h * h;
  const double omega_eb = k * k * std::sqrt(m.young * inertia / (m.density * area));
  const double kappa = 10 * (1 + m.poisson) / (12 + 11 * m.poisson);
  const double omega_t =
      omega_eb / std::sqrt(1 + inertia / area * k * k * (1 + m.young / (kappa * m.mu())));
  const pba::beam::TipProbe tip(sim.phyxels(), length, a);
  const auto tip_y = [&] { return tip.displacement_y(); };
  // Sample the tip 200 times per period (advance_to keeps the substeps equal).
  const double period_t = 2 * M_PI / omega_t, sample = period_t / 200;
  std::vector<double> crossings;
  double prev = tip_y(), t_prev = 0;
  for (int i = 1; i <= 500; ++i) {
    sim.advance_to(i * sample);
    const double y = tip_y();
    if ((prev > 0) != (y > 0) && i > 1) crossings.push_back(t_prev + sample * prev / (prev - y));
    prev = y, t_prev = sim.time();
  }
  Row r;
  r.case_name = "plate";
  r.s = s;
  r.spacing = a;
  r.reference = period_t;
  r.reference_eb = 2 * M_PI / omega_eb;
  r.ok = crossings.size() >= 3;
  if (r.ok) {  // crossings are half a period apart; fit the mean spacing of all of them
    r.simulated = 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
    r.error = r.simulated / r.reference - 1;
    r.error_eb = r.simulated / r.reference_eb - 1;
  }
  r.phyxels = sim.phyxels().size();
  r.neighbors = sim.rest_report().neighbors_mean;
  r.substeps = sim.substeps();
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

// Least-squares slope of log|error| against log(spacing).
double convergence_order(const std::vector<Row>& rows) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const Row& r : rows) {
    if (!r.ok || r.error == 0) continue;
    const double x = std::log(r.spacing), y = std::log(std::abs(r.error));
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  if (n < 2) return NAN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void print_row(const Row& r, std::FILE* csv) {
  std::fprintf(stderr,
               "%-10s %-16s %8.3g  n_h %d  phyxels %6zu  nb %5.1f  substeps %7zu  %7.2f s  "
               "sim %.5e  ref %.5e  err %+7.2f%%  (EB %+7.2f%%)%s\n",
               r.case_name.c_str(), r.sweep.c_str(), r.value, r.s.n_h, r.phyxels, r.neighbors,
               r.substeps, r.wall_s, r.simulated, r.reference, 100 * r.error, 100 * r.error_eb,
               r.ok ? "" : "  NOT SETTLED");
  std::fprintf(csv, "%s,%s,%g,%d,%g,%d,%g,%g,%g,%g,%zu,%.2f,%zu,%.4f,%.6e,%.6e,%.6f,%.6e,%.6f,%d\n",
               r.case_name.c_str(), r.sweep.c_str(), r.value, r.s.n_h, r.spacing, r.s.neighbors,
               r.s.support_factor, r.s.cfl, r.s.volume_stiffness, r.s.hourglass, r.phyxels,
               r.neighbors, r.substeps, r.wall_s, r.simulated, r.reference, r.error, r.reference_eb,
               r.error_eb, r.ok ? 1 : 0);
  std::fflush(csv);
}

}  // namespace
}  // namespace pba

int main(int argc, char** argv) {
  using namespace pba;
  bool quick = false;
  std::string dir = ".", only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "-o") && i + 1 < argc)
      dir = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      omp_set_num_threads(std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: %s [--quick] [-o DIR] [--threads N] [--only cantilever|plate|sweeps]\n",
                   argv[0]);
      return 2;
    }
  }
  std::filesystem::create_directories(dir);
  const std::string path = (std::filesystem::path(dir) / "accuracy.csv").string();
  std::FILE* csv = std::fopen(path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(csv,
               "case,sweep,value,n_h,spacing,neighbors,support_factor,cfl,volume_stiffness,"
               "hourglass,phyxels,neighbors_mean,substeps,wall_s,simulated,reference,error,"
               "reference_eb,error_eb,settled\n");

  const std::vector<int> spacings =
      quick ? std::vector<int>{3, 4, 6} : std::vector<int>{4, 6, 8, 10};
  std::vector<Row> rows;
  auto run = [&](Row (*f)(const Settings&), const Settings& s, const char* sweep, double value) {
    Row r = f(s);
    r.sweep = sweep;
    r.value = value;
    print_row(r, csv);
    rows.push_back(r);
    return r;
  };

  std::vector<Row> cant, plt;
  if (only.empty() || only == "cantilever")
    for (int n : spacings) {
      Settings s;
      s.n_h = n;
      cant.push_back(run(cantilever, s, "spacing", n));
    }
  if (only.empty() || only == "plate")
    for (int n : quick ? std::vector<int>{3, 4} : std::vector<int>{4, 6, 8}) {
      Settings s;
      s.n_h = n;  // cfl 0.9: the period does not depend on it (the cfl sweep below)
      plt.push_back(run(plate, s, "spacing", n));
    }

  if (only.empty() || only == "sweeps") {
    // Sweeps on the cantilever at a mid resolution; one setting changed at a time.
    const int n = quick ? 4 : 6;
    auto sweep = [&](const char* name, auto set, std::vector<double> values) {
      for (double v : values) {
        Settings s;
        s.n_h = n;
        set(s, v);
        run(cantilever, s, name, v);
      }
    };
    sweep(
        "clamp_pinned", [](Settings& s, double) { s.clamp = beam::Clamp::Pinned; },
        std::vector<double>{1});
    sweep(
        "neighbors", [](Settings& s, double v) { s.neighbors = static_cast<int>(v); },
        quick ? std::vector<double>{10, 24} : std::vector<double>{10, 16, 24, 32});
    sweep(
        "support_factor", [](Settings& s, double v) { s.support_factor = v; },
        quick ? std::vector<double>{1.25, 2.0} : std::vector<double>{1.25, 1.5, 2.0});
    sweep(
        "cfl", [](Settings& s, double v) { s.cfl = v; },
        quick ? std::vector<double>{0.5} : std::vector<double>{0.25, 0.5, 0.9});
    sweep(
        "volume_stiffness", [](Settings& s, double v) { s.volume_stiffness = v; },
        quick ? std::vector<double>{1.0} : std::vector<double>{0.1, 1.0});
    sweep(
        "hourglass", [](Settings& s, double v) { s.hourglass = v; },
        quick ? std::vector<double>{0.1} : std::vector<double>{0.02, 0.1, 0.5});
    // The time step on the plate, where it matters (dynamics), and its clamp.
    if (!quick) {
      for (double f : {0.25, 0.5}) {
        Settings s;
        s.n_h = 4;
        s.cfl = f;
        run(plate, s, "cfl", f);
      }
      Settings s;
      s.n_h = 4;
      s.clamp = beam::Clamp::Pinned;
      run(plate, s, "clamp_pinned", 1);
    }
  }
  std::fclose(csv);
  if (cant.size() >= 2)
    std::printf("cantilever convergence order (|error| ~ spacing^p): p = %.2f\n",
                convergence_order(cant));
  if (plt.size() >= 2)
    std::printf("plate convergence order (|error| ~ spacing^p): p = %.2f\n",
                convergence_order(plt));
  std::printf("wrote %s (%zu rows)\n", path.c_str(), rows.size());
  return 0;
}
