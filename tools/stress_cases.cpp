#include "tools/stress_cases.h"

#include "tools/stress_drops.h"

#include <cmath>
#include <random>

namespace pba {

namespace stress {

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
  b.material.damping = 0;  // the cases are undamped unless they set damping
  return b;
}

BodySetup cube(double young, double poisson, int n) {
  BodySetup b = lattice(n, n, n, 0.1, kSpacing, 7);
  b.material.young = young;
  b.material.poisson = poisson;
  return b;
}

Vec3 centroid(const std::vector<Vec3>& x) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : x) c += p;
  return c / static_cast<double>(x.size());
}

void add_noise(BodySetup& b, double strain, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double v = strain * b.material.wave_speed();
  b.velocity.resize(b.rest.size(), Vec3::Zero());
  for (Vec3& x : b.velocity) x += v * Vec3(u(rng), u(rng), u(rng));
}

SimulationSetup on_ground(BodySetup b, bool gravity) {
  SimulationSetup s;
  s.bodies.push_back(std::move(b));
  s.gravity = gravity ? Vec3(0, -9.81, 0) : Vec3::Zero();
  Collider ground;  // plane y = 0, friction 0.5, no bounce
  s.colliders.push_back(ground);
  return s;
}

StressCase make_case(std::string group, std::string name, SimulationSetup s, double factor) {
  StressCase c;
  c.group = std::move(group);
  c.name = std::move(name);
  c.setup = std::move(s);
  c.step_factor = factor;
  return c;
}

}  // namespace stress

namespace {

using namespace stress;
using Cases = std::vector<StressCase>;
std::vector<double> pick(bool quick, std::vector<double> short_list, std::vector<double> full) {
  return quick ? short_list : full;
}
const auto fmt = format_number;

// Noisy cubes over materials (E, nu) and step factors.
void grid(bool quick, Cases& out) {
  for (double e : pick(quick, {1e3, 1e9}, {1e3, 1e5, 1e7, 1e9}))
    for (double nu : pick(quick, {0.3, 0.49}, {0.0, 0.3, 0.45, 0.49}))
      for (double f : pick(quick, {0.5, 2.0}, {0.25, 0.5, 1.0, 2.0})) {
        BodySetup b = cube(e, nu);
        add_noise(b, 0.01, 11);
        out.push_back(make_case(
            "grid",
            "cube E=" + fmt("%.0e", e) + " nu=" + fmt("%.2f", nu) + " step=" + fmt("%.2f", f) + "x",
            on_ground(std::move(b)), f));
      }
}

// Strong jitter and the fewest neighbours a job allows; uniformly random points.
void sparse(bool quick, Cases& out) {
  {
    BodySetup b = lattice(6, 6, 6, 0.4, kSpacing, 3);
    b.material.young = 1e5;
    b.neighbors = 6;
    add_noise(b, 0.01, 5);
    out.push_back(make_case("sparse", "jitter 0.4, 6 neighbours", on_ground(std::move(b))));
  }
  if (quick) return;
  BodySetup b = lattice(6, 6, 6, 0.0, kSpacing, 3);  // no lattice at all
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 6 * kSpacing);
  for (Vec3& x : b.rest) x = Vec3(u(rng), kSpacing + u(rng), u(rng));
  b.material.young = 1e5;
  b.neighbors = 8;
  out.push_back(
      make_case("sparse", "uniform random points, 8 neighbours", on_ground(std::move(b))));
}

// One layer thin: a sheet (coplanar neighbours) dropped flat, and a rod.
void thin(bool quick, Cases& out) {
  {
    BodySetup b = lattice(10, 1, 10, 0.05, 0.05, 4);
    b.material.young = 1e5;
    out.push_back(make_case("thin", "sheet 10x1x10 dropped", on_ground(std::move(b))));
  }
  if (quick) return;
  BodySetup b = lattice(12, 1, 1, 0.05, 0.05, 4);
  b.material.young = 1e5;
  out.push_back(make_case("thin", "rod 12x1x1 dropped", on_ground(std::move(b))));
  BodySetup t = lattice(10, 1, 10, 0.05, 0.05, 4);
  t.material.young = 1e7;
  t.material.poisson = 0.45;
  add_noise(t, 0.01, 8);
  out.push_back(make_case("thin", "sheet 10x1x10 E=1e7 nu=0.45 noisy", on_ground(std::move(t))));
}

// Squash flat: start at a fraction of the height (det F = that fraction), release.
void squash(bool quick, Cases& out) {
  for (double kv : pick(quick, {0.0}, {0.0, 1e5}))
    for (double ratio : pick(quick, {0.05}, {0.2, 0.05})) {
      BodySetup b = cube(1e5, 0.3);
      b.material.volume_stiffness = kv;
      std::vector<Vec3> squashed = b.rest;
      for (Vec3& x : squashed) x.y() = kSpacing + (x.y() - kSpacing) * ratio;
      StressCase c = make_case("squash",
                               "squashed to " + fmt("%.0f", 100 * ratio) + "% height" +
                                   (kv > 0 ? ", volume_stiffness = E" : ""),
                               on_ground(std::move(b)));
      c.start = squashed;
      out.push_back(std::move(c));
    }
}

// High-speed impact onto the ground.
void impact(bool quick, Cases& out) {
  for (double v : pick(quick, {50.0}, {20.0, 100.0}))
    for (double e : pick(quick, {1e5}, {1e4, 1e6})) {
      BodySetup b = cube(e, 0.3);
      b.velocity.assign(b.rest.size(), Vec3(0, -v, 0));
      out.push_back(make_case("impact",
                              fmt("%.0f m/s", v) + " onto the ground, E=" + fmt("%.0e", e),
                              on_ground(std::move(b))));
    }
}

// Large rotation: rotated 120 degrees from rest and spinning fast, no gravity; a twisted column.
void rotation(bool quick, Cases& out) {
  {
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
    StressCase c =
        make_case("rotation", "rotated 120 deg, spinning " + fmt("%.0f", spin) + " rad/s", s);
    c.start = start;
    out.push_back(std::move(c));
  }
  if (quick) return;
  // Twist: top half turned 90 degrees about the vertical axis.
  BodySetup b = lattice(4, 12, 4, 0.05, kSpacing, 6);
  b.material.young = 1e5;
  const Vec3 c0 = centroid(b.rest);
  std::vector<Vec3> start;
  for (const Vec3& x : b.rest) {
    const double a = 0.5 * M_PI * std::clamp((x.y() - c0.y()) / (0.12), 0.0, 1.0);
    start.push_back(c0 + Eigen::AngleAxisd(a, Vec3::UnitY()) * (x - c0));
  }
  StressCase c = make_case("rotation", "column twisted 90 deg and released", on_ground(b));
  c.start = start;
  out.push_back(std::move(c));
}

// Inside out: mirrored start, det F = -1 everywhere.
void inverted(bool quick, Cases& out) {
  BodySetup b = cube(1e5, 0.3);
  const Vec3 c0 = centroid(b.rest);
  std::vector<Vec3> start;
  for (const Vec3& x : b.rest) start.push_back(Vec3(2 * c0.x() - x.x(), x.y(), x.z()));
  StressCase c = make_case("inverted", "mirrored start (det F = -1)", on_ground(b));
  c.start = start;
  if (quick) c.max_time = 1.2;
  out.push_back(std::move(c));
}

// Drops of job files a newcomer writes first (tools/stress_drops.h).
void drops(bool quick, Cases& out) {
  for (const DropSpec& d : drop_grid(quick)) out.push_back(drop_case(d, PBA_SOURCE_DIR));
}

// The groups of the suite, in report order.
constexpr void (*kGroups[])(bool, Cases&) = {grid,   sparse,   thin,     squash,
                                             impact, rotation, inverted, drops};

}  // namespace

std::vector<StressCase> stress_cases(bool quick) {
  Cases cases;
  for (auto group : kGroups) group(quick, cases);
  if (quick)  // drops run to their end (a stop at the impact is what they look for)
    for (StressCase& c : cases)
      if (c.group != "drop") c.max_substeps = std::min(c.max_substeps, 300);
  return cases;
}

std::vector<StressCase> step_search_cases(bool quick) {
  Cases cases;
  std::vector<std::pair<double, double>> materials = {{1e5, 0.3}, {1e7, 0.45}, {1e9, 0.49}};
  if (quick) materials = {{1e5, 0.3}};
  for (auto [e, nu] : materials) {
    BodySetup b = cube(e, nu);
    add_noise(b, 0.01, 11);
    StressCase c = make_case("search", "cube E=" + fmt("%.0e", e) + " nu=" + fmt("%.2f", nu),
                             on_ground(std::move(b)));
    c.max_substeps = quick ? 200 : 1000;
    cases.push_back(std::move(c));
  }
  if (!quick) {
    BodySetup b = lattice(10, 1, 10, 0.05, 0.05, 4);
    b.material.young = 1e5;
    add_noise(b, 0.01, 8);
    StressCase c = make_case("search", "sheet 10x1x10 E=1e+05 nu=0.30", on_ground(std::move(b)));
    c.max_substeps = 1000;
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace pba
