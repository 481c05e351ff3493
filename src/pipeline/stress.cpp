#include "pipeline/stress.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "sim/simulator.h"
#include "sim/watchdog.h"
#include "util/error.h"

namespace pba {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kSpacing = 0.02;  // m between phyxels of every stress body

// A jittered lattice box of nx * ny * nz phyxels, bottom `lift` above the ground y = 0.
BodySetup lattice(int nx, int ny, int nz, double jitter, double lift, unsigned seed) {
  BodySetup b;
  b.name = "stress";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter * kSpacing, jitter * kSpacing);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        b.rest.emplace_back((i + 0.5) * kSpacing + u(rng), lift + (j + 0.5) * kSpacing + u(rng),
                            (k + 0.5) * kSpacing + u(rng));
  b.solid_volume = nx * ny * nz * std::pow(kSpacing, 3);
  b.material.density = 1000;
  return b;
}

Vec3 centroid(const std::vector<Vec3>& x) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : x) c += p;
  return c / static_cast<double>(x.size());
}

// Random velocities of amplitude `strain` times the wave speed: excite every mode, the highest
// (which decides stability) included.
void add_noise(BodySetup& b, double strain, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double v = strain * b.material.wave_speed();
  b.velocity.resize(b.rest.size(), Vec3::Zero());
  for (Vec3& x : b.velocity) x += v * Vec3(u(rng), u(rng), u(rng));
}

SimulationSetup on_ground(BodySetup b, bool gravity = true) {
  SimulationSetup s;
  s.bodies.push_back(std::move(b));
  s.gravity = gravity ? Vec3(0, -9.81, 0) : Vec3::Zero();
  Collider ground;  // plane y = 0, friction 0.5, no bounce
  s.colliders.push_back(ground);
  return s;
}

StressCase make(std::string group, std::string name, SimulationSetup s, double factor = 0.5) {
  StressCase c;
  c.group = std::move(group);
  c.name = std::move(name);
  c.setup = std::move(s);
  c.step_factor = factor;
  return c;
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

BodySetup cube(double young, double poisson, int n = 6) {
  BodySetup b = lattice(n, n, n, 0.1, kSpacing, 7);
  b.material.young = young;
  b.material.poisson = poisson;
  return b;
}

// Independent of the watchdog: finite state, energy not above its start by half the scale,
// every phyxel within reach of where it could have got to.
struct ExplosionCheck {
  double e0 = 0, scale = 0, reach = 0, vmax = 0;
  Vec3 c0;
  explicit ExplosionCheck(const Simulator& sim) {
    const Phyxels& p = sim.phyxels();
    const EnergyReport e = sim.energy();
    e0 = e.total();
    double mass = 0, extent = 0, lowest = INFINITY;
    c0 = centroid(p.position);
    for (std::size_t i = 0; i < p.size(); ++i) {
      mass += p.mass[i];
      extent = std::max(extent, (p.position[i] - c0).norm());
      lowest = std::min(lowest, p.position[i].y());
      vmax = std::max(vmax, p.velocity[i].norm());
    }
    scale = e.kinetic + e.internal.total() +
            mass * sim.setup().gravity.norm() * (2 * extent + std::abs(lowest)) + 1e-9;
    reach = 3 * extent + 1.0;
  }
  // Empty when the state is sane, else what is wrong.
  std::string check(const Simulator& sim) const {
    const Phyxels& p = sim.phyxels();
    const double t = sim.time(), g = sim.setup().gravity.norm();
    const double limit = reach + vmax * t + 0.5 * g * t * t;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.position[i].allFinite() || !p.velocity[i].allFinite())
        return "phyxel " + std::to_string(i) + " non-finite";
      if ((p.position[i] - c0).norm() > limit)
        return "phyxel " + std::to_string(i) + " " + fmt("%.3g", (p.position[i] - c0).norm()) +
               " m from the start, beyond any reachable " + fmt("%.3g", limit) + " m";
    }
    const double e = sim.energy().total();
    if (!std::isfinite(e)) return "energy non-finite";
    if ((e - e0) / scale > 0.5)
      return "energy grew by " + fmt("%.3g", (e - e0) / scale) + " x scale";
    return "";
  }
};

double cfl_formula_step(const Simulator& sim) {
  const Phyxels& p = sim.phyxels();
  double dt = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    dt = std::min(dt, p.mean_spacing[i] / sim.setup().bodies[p.body[i]].material.wave_speed());
  return dt;
}

}  // namespace

const char* to_string(StressOutcome o) {
  switch (o) {
    case StressOutcome::Stable:
      return "stable";
    case StressOutcome::Stopped:
      return "stopped";
    case StressOutcome::Exploded:
      return "EXPLODED";
  }
  return "?";
}

std::vector<StressCase> stress_cases(bool quick) {
  std::vector<StressCase> cases;
  const std::vector<double> youngs =
      quick ? std::vector<double>{1e3, 1e9} : std::vector<double>{1e3, 1e5, 1e7, 1e9};
  const std::vector<double> poissons =
      quick ? std::vector<double>{0.3, 0.49} : std::vector<double>{0.0, 0.3, 0.45, 0.49};
  const std::vector<double> factors =
      quick ? std::vector<double>{0.5, 2.0} : std::vector<double>{0.25, 0.5, 1.0, 2.0};
  for (double e : youngs)
    for (double nu : poissons)
      for (double f : factors) {
        BodySetup b = cube(e, nu);
        add_noise(b, 0.01, 11);
        cases.push_back(make(
            "grid",
            "cube E=" + fmt("%.0e", e) + " nu=" + fmt("%.2f", nu) + " step=" + fmt("%.2f", f) + "x",
            on_ground(std::move(b)), f));
      }

  {  // sparse: strong jitter and the fewest neighbours a job allows
    BodySetup b = lattice(6, 6, 6, 0.4, kSpacing, 3);
    b.material.young = 1e5;
    b.neighbors = 6;
    add_noise(b, 0.01, 5);
    cases.push_back(make("sparse", "jitter 0.4, 6 neighbours", on_ground(std::move(b))));
  }
  if (!quick) {  // uniformly random points (no lattice at all)
    BodySetup b = lattice(6, 6, 6, 0.0, kSpacing, 3);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(0, 6 * kSpacing);
    for (Vec3& x : b.rest) x = Vec3(u(rng), kSpacing + u(rng), u(rng));
    b.material.young = 1e5;
    b.neighbors = 8;
    cases.push_back(make("sparse", "uniform random points, 8 neighbours", on_ground(std::move(b))));
  }
  {  // one layer thin: a sheet (coplanar neighbours) dropped flat, and a rod
    BodySetup b = lattice(10, 1, 10, 0.05, 0.05, 4);
    b.material.young = 1e5;
    cases.push_back(make("thin", "sheet 10x1x10 dropped", on_ground(std::move(b))));
  }
  if (!quick) {
    BodySetup b = lattice(12, 1, 1, 0.05, 0.05, 4);
    b.material.young = 1e5;
    cases.push_back(make("thin", "rod 12x1x1 dropped", on_ground(std::move(b))));
    BodySetup t = lattice(10, 1, 10, 0.05, 0.05, 4);
    t.material.young = 1e7;
    t.material.poisson = 0.45;
    add_noise(t, 0.01, 8);
    cases.push_back(make("thin", "sheet 10x1x10 E=1e7 nu=0.45 noisy", on_ground(std::move(t))));
  }
  for (double kv : quick ? std::vector<double>{0.0} : std::vector<double>{0.0, 1e5}) {
    // squash flat: start at 5% of the height (det F = 0.05), release
    for (double ratio : quick ? std::vector<double>{0.05} : std::vector<double>{0.2, 0.05}) {
      BodySetup b = cube(1e5, 0.3);
      b.material.volume_stiffness = kv;
      std::vector<Vec3> squashed = b.rest;
      for (Vec3& x : squashed) x.y() = kSpacing + (x.y() - kSpacing) * ratio;
      const SimulationSetup s = on_ground(std::move(b));
      StressCase c = make("squash",
                          "squashed to " + fmt("%.0f", 100 * ratio) + "% height" +
                              (kv > 0 ? ", volume_stiffness = E" : ""),
                          s);
      c.start = squashed;
      cases.push_back(std::move(c));
    }
  }
  for (double v : quick ? std::vector<double>{50.0} : std::vector<double>{20.0, 100.0}) {
    for (double e : quick ? std::vector<double>{1e5} : std::vector<double>{1e4, 1e6}) {
      BodySetup b = cube(e, 0.3);
      b.velocity.assign(b.rest.size(), Vec3(0, -v, 0));
      cases.push_back(make("impact", fmt("%.0f m/s", v) + " onto the ground, E=" + fmt("%.0e", e),
                           on_ground(std::move(b))));
    }
  }
  {  // large rotation: rotated 120 degrees from rest and spinning fast, no gravity
    BodySetup b = cube(1e5, 0.3);
    const Vec3 c0 = centroid(b.rest);
    const Vec3 axis = Vec3(1, 1, 1).normalized();
    const Eigen::AngleAxisd rot(2 * M_PI / 3, axis);
    const double spin = quick ? 20 : 40;  // rad/s; rim speed a few m/s
    std::vector<Vec3> start;
    b.velocity.clear();
    for (const Vec3& x : b.rest) {
      start.push_back(c0 + rot * (x - c0) + Vec3(0, 0.5, 0));
      b.velocity.push_back(spin * axis.cross(rot * (x - c0)));
    }
    SimulationSetup s;
    s.gravity = Vec3::Zero();
    s.bodies.push_back(std::move(b));
    StressCase c = make("rotation", "rotated 120 deg, spinning " + fmt("%.0f", spin) + " rad/s", s);
    c.start = start;
    cases.push_back(std::move(c));
  }
  if (!quick) {  // twist: top half turned 90 degrees about the vertical axis
    BodySetup b = lattice(4, 12, 4, 0.05, kSpacing, 6);
    b.material.young = 1e5;
    const Vec3 c0 = centroid(b.rest);
    std::vector<Vec3> start;
    for (const Vec3& x : b.rest) {
      const double a = 0.5 * M_PI * std::clamp((x.y() - c0.y()) / (0.12), 0.0, 1.0);
      start.push_back(c0 + Eigen::AngleAxisd(a, Vec3::UnitY()) * (x - c0));
    }
    StressCase c = make("rotation", "column twisted 90 deg and released", on_ground(b));
    c.start = start;
    cases.push_back(std::move(c));
  }
  {  // inside out: mirrored start, det F = -1 everywhere
    BodySetup b = cube(1e5, 0.3);
    const Vec3 c0 = centroid(b.rest);
    std::vector<Vec3> start;
    for (const Vec3& x : b.rest) start.push_back(Vec3(2 * c0.x() - x.x(), x.y(), x.z()));
    StressCase c = make("inverted", "mirrored start (det F = -1)", on_ground(b));
    c.start = start;
    if (quick) c.max_time = 1.2;
    cases.push_back(std::move(c));
  }
  if (quick)
    for (StressCase& c : cases) c.max_substeps = std::min(c.max_substeps, 300);
  return cases;
}

StressResult run_stress_case(const StressCase& c) {
  const auto t0 = Clock::now();
  StressResult r;
  r.group = c.group;
  r.name = c.name;
  r.step_factor = c.step_factor;
  r.young = c.setup.bodies.at(0).material.young;
  r.poisson = c.setup.bodies[0].material.poisson;
  SimulationSetup s = c.setup;
  s.cfl = c.step_factor;
  try {
    Simulator sim(s);
    if (!c.start.empty()) sim.mutable_phyxels().position = c.start;
    r.phyxels = sim.phyxels().size();
    r.time_step = sim.time_step();
    r.cfl_formula = cfl_formula_step(sim);
    r.stable_limit = sim.omega_max() > 0 ? 2 / sim.omega_max() : INFINITY;
    const ExplosionCheck check(sim);
    try {
      Watchdog watchdog(sim);
      const double frame = 50 * sim.time_step();
      const double end = std::min(c.max_time, c.max_substeps * sim.time_step());
      const int frames = std::max(1, static_cast<int>(std::ceil(end / frame - 1e-9)));
      for (int k = 1; k <= frames; ++k) {
        sim.advance_to(std::min(end, k * frame));
        watchdog.check(sim, k, sim.deformation_gradients());
        if (const std::string bad = check.check(sim); !bad.empty()) {
          r.outcome = StressOutcome::Exploded;
          r.message = "missed by the watchdog at t = " + fmt("%.4g", sim.time()) + " s: " + bad;
          break;
        }
      }
    } catch (const SimulationError& e) {
      r.outcome = StressOutcome::Stopped;
      r.message = e.what();
    }
    r.substeps = sim.substeps();
    r.sim_time = sim.time();
    const double e = sim.energy().total();
    r.energy_change = std::isfinite(e) ? (e - check.e0) / check.scale : NAN;
  } catch (const SimulationError& e) {
    r.outcome = StressOutcome::Stopped;
    r.message = e.what();
  } catch (const InputError& e) {
    r.outcome = StressOutcome::Stopped;
    r.message = std::string("rejected: ") + e.what();
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

std::vector<StressCase> step_search_cases(bool quick) {
  std::vector<StressCase> cases;
  std::vector<std::pair<double, double>> materials = {{1e5, 0.3}, {1e7, 0.45}, {1e9, 0.49}};
  if (quick) materials = {{1e5, 0.3}};
  for (auto [e, nu] : materials) {
    BodySetup b = cube(e, nu);
    add_noise(b, 0.01, 11);
    StressCase c = make("search", "cube E=" + fmt("%.0e", e) + " nu=" + fmt("%.2f", nu),
                        on_ground(std::move(b)));
    c.max_substeps = quick ? 200 : 1000;
    cases.push_back(std::move(c));
  }
  if (!quick) {
    BodySetup b = lattice(10, 1, 10, 0.05, 0.05, 4);
    b.material.young = 1e5;
    add_noise(b, 0.01, 8);
    StressCase c = make("search", "sheet 10x1x10 E=1e+05 nu=0.30", on_ground(std::move(b)));
    c.max_substeps = 1000;
    cases.push_back(std::move(c));
  }
  return cases;
}

StepSearch largest_stable_step(const StressCase& base, int iterations) {
  StepSearch out;
  out.name = base.name;
  out.young = base.setup.bodies[0].material.young;
  out.poisson = base.setup.bodies[0].material.poisson;
  {
    SimulationSetup s = base.setup;
    Simulator sim(s);  // default cfl 0.5: the step a job gets
    out.default_step = sim.time_step();
    out.cfl_formula = cfl_formula_step(sim);
    out.stable_limit = 2 / sim.omega_max();
  }
  const auto stable = [&](double dt) {
    StressCase c = base;
    c.setup.time_step = dt;
    c.step_factor = 1e9;  // the simulator's own limit off: the user step is taken as given
    return run_stress_case(c).outcome == StressOutcome::Stable;
  };
  // Bracket around the smaller of the two estimates (thin sheets: 2 / omega is far below r / c).
  const double guess = std::min(out.cfl_formula, out.stable_limit);
  double lo = 0.25 * guess, hi = 4 * guess;
  if (!stable(lo)) return out;  // largest_stable = 0: not even a quarter is stable
  if (stable(hi)) {
    out.largest_stable = hi;
    return out;
  }
  for (int k = 0; k < iterations; ++k) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  out.largest_stable = lo;
  return out;
}

std::string stress_markdown(const std::vector<StressResult>& results,
                            const std::vector<StepSearch>& searches) {
  std::ostringstream o;
  int counts[3] = {0, 0, 0};
  for (const StressResult& r : results) ++counts[static_cast<int>(r.outcome)];
  o << "| group | case | phyxels | step (s) | step / CFL formula | step / (2/omega) | substeps "
       "| t reached (s) | energy change / scale | outcome | message | wall (s) |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const StressResult& r : results) {
    std::string msg = r.message;
    for (char& ch : msg)
      if (ch == '|') ch = '/';
    o << "| " << r.group << " | " << r.name << " | " << r.phyxels << " | "
      << fmt("%.3g", r.time_step) << " | " << fmt("%.3f", r.time_step / r.cfl_formula) << " | "
      << fmt("%.3f", r.time_step / r.stable_limit) << " | " << r.substeps << " | "
      << fmt("%.3g", r.sim_time) << " | " << fmt("%+.3f", r.energy_change) << " | "
      << to_string(r.outcome) << " | " << msg << " | " << fmt("%.2f", r.wall_s) << " |\n";
  }
  o << "\n"
    << results.size() << " cases: " << counts[0] << " stable, " << counts[1]
    << " stopped by the watchdog, " << counts[2] << " exploded.\n";
  if (!searches.empty()) {
    o << "\nLargest stable time step (bisection on time_step, the simulator's limit off):\n\n";
    o << "| case | CFL formula r/c (s) | 2/omega_max (s) | largest stable (s) | largest / CFL "
         "formula | largest / (2/omega) | default step / largest |\n";
    o << "|---|---|---|---|---|---|---|\n";
    for (const StepSearch& s : searches)
      o << "| " << s.name << " | " << fmt("%.3g", s.cfl_formula) << " | "
        << fmt("%.3g", s.stable_limit) << " | " << fmt("%.3g", s.largest_stable) << " | "
        << fmt("%.2f", s.largest_stable / s.cfl_formula) << " | "
        << fmt("%.2f", s.largest_stable / s.stable_limit) << " | "
        << fmt("%.2f", s.default_step / s.largest_stable) << " |\n";
  }
  return o.str();
}

std::string stress_csv(const std::vector<StressResult>& results,
                       const std::vector<StepSearch>& searches) {
  std::ostringstream o;
  o << "kind,group,case,young,poisson,phyxels,step_factor,time_step,cfl_formula,stable_limit,"
       "substeps,sim_time,energy_change,outcome,wall_s,message\n";
  const auto quoted = [](std::string s) {
    for (char& ch : s)
      if (ch == '"') ch = '\'';
    return "\"" + s + "\"";
  };
  for (const StressResult& r : results)
    o << "case," << r.group << "," << quoted(r.name) << "," << r.young << "," << r.poisson << ","
      << r.phyxels << "," << r.step_factor << "," << r.time_step << "," << r.cfl_formula << ","
      << r.stable_limit << "," << r.substeps << "," << r.sim_time << "," << r.energy_change << ","
      << to_string(r.outcome) << "," << r.wall_s << "," << quoted(r.message) << "\n";
  for (const StepSearch& s : searches)
    o << "largest_stable_step,search," << quoted(s.name) << "," << s.young << "," << s.poisson
      << ",,," << s.largest_stable << "," << s.cfl_formula << "," << s.stable_limit
      << ",,,,,,\"default step " << s.default_step << "\"\n";
  return o.str();
}

int run_stress(const StressOptions& opt) {
  std::vector<StressResult> results;
  for (const StressCase& c : stress_cases(opt.quick)) {
    results.push_back(run_stress_case(c));
    const StressResult& r = results.back();
    if (!opt.quiet)
      std::fprintf(stderr, "%-9s %-8s %-55s %.2fs\n", to_string(r.outcome), r.group.c_str(),
                   r.name.c_str(), r.wall_s);
  }
  std::vector<StepSearch> searches;
  for (const StressCase& c : step_search_cases(opt.quick)) {
    searches.push_back(largest_stable_step(c, opt.quick ? 3 : 7));
    if (!opt.quiet)
      std::fprintf(stderr, "largest stable step %-40s %.3g s\n", c.name.c_str(),
                   searches.back().largest_stable);
  }
  const std::string md = stress_markdown(results, searches);
  std::cout << md;
  if (!opt.output_dir.empty()) {
    std::filesystem::create_directories(opt.output_dir);
    std::ofstream(std::filesystem::path(opt.output_dir) / "stress.md") << md;
    std::ofstream(std::filesystem::path(opt.output_dir) / "stress.csv")
        << stress_csv(results, searches);
  }
  int exploded = 0;
  for (const StressResult& r : results) exploded += r.outcome == StressOutcome::Exploded;
  return exploded;
}

}  // namespace pba
