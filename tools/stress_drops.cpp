// The drop grid of the stress suite: the scenes a newcomer writes first, written as job files and
// built by the scene builder (the same path as `pba render`): a primitive or the bunny of
// default material but for E, default damping and cfl, dropped onto the ground plane, at several
// resolutions, heights and rotated starts. Each drop starts just above the ground with the speed
// of its fall (the free fall itself tests nothing) and runs 0.3 s past the impact.
#include "tools/stress_drops.h"

#include <cmath>
#include <string>

#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "util/error.h"

namespace pba {

namespace {

struct Shape {
  const char* name;
  const char* keys;     // shape and size lines of the job
  double smallest = 0;  // m, the smallest dimension (phyxels across it set the spacing)
};

// Smallest dimension 0.1 m (the torus tube 0.05 m), about the size of the render jobs' objects.
constexpr Shape kShapes[] = {
    {"box", "shape = \"box\"\nsize = [0.2, 0.1, 0.15]", 0.1},
    {"sphere", "shape = \"sphere\"\nsize = [0.05]", 0.1},
    {"cylinder", "shape = \"cylinder\"\nsize = [0.05, 0.15]", 0.1},
    {"torus", "shape = \"torus\"\nsize = [0.07, 0.025]", 0.05},
    {"capsule", "shape = \"capsule\"\nsize = [0.05, 0.1]", 0.1},
    {"bunny", "shape = \"mesh\"\nmesh = \"assets/bunny.obj\"\nscale = 0.3", 0.18},
};

std::string number(double x) {
  return format_number("%.6g", x);
}

}  // namespace

StressCase drop_case(const DropSpec& d, const std::string& root) {
  const Shape* shape = nullptr;
  for (const Shape& s : kShapes)
    if (d.shape == s.name) shape = &s;
  if (!shape) throw InternalError("drop_case: unknown shape " + d.shape);
  const double spacing = shape->smallest / d.across;
  std::string material = "young = " + number(d.young) + "\n", suffix;
  if (d.hourglass > 0) {
    material += "hourglass = " + number(d.hourglass) + "\n";
    suffix += ", hourglass " + number(d.hourglass);
  }
  if (d.damping) {
    material += "damping = " + number(*d.damping) + "\n";
    suffix += ", damping " + number(*d.damping) + " s";
  }
  const std::string job = std::string("[simulation]\nduration = 1.0\n[[object]]\n") + shape->keys +
                          "\nphyxel_spacing = " + number(spacing) + "\nrotation = [" +
                          (d.rotated ? "35.0, 20.0, 50.0" : "0.0, 0.0, 0.0") +
                          "]\n[object.material]\n" + material +
                          "[[collider]]\ntype = \"plane\"\npoint = [0.0, 0.0, 0.0]\n"
                          "normal = [0.0, 1.0, 0.0]\n";
  Scene scene = build_scene(parse_job(job, root + "/drop.toml"), false);
  // Lift the body so its lowest phyxel is one spacing above the ground, moving at the speed of
  // a fall from d.height.
  BodySetup& b = scene.sim.bodies.at(0);
  double lowest = INFINITY;
  for (const Vec3& x : b.rest) lowest = std::min(lowest, x.y());
  const double lift = spacing - lowest, speed = std::sqrt(2 * 9.81 * d.height);
  for (Vec3& x : b.rest) x.y() += lift;
  b.velocity.assign(b.rest.size(), Vec3(0, -speed, 0));
  const double cfl =
      scene.sim.cfl;  // read before the setup is moved (argument order is unspecified)
  StressCase c = stress::make_case(
      "drop",
      std::string(shape->name) + " E=" + format_number("%.0e", d.young) + " from " +
          format_number("%.1f", d.height) + " m, " + std::to_string(d.across) + " across" +
          (d.rotated ? ", rotated" : "") + suffix,
      std::move(scene.sim), cfl);
  c.max_time = spacing / speed + 0.3;
  c.max_substeps = 1 << 30;  // every drop runs to its end
  return c;
}

std::vector<DropSpec> drop_grid(bool quick) {
  if (quick)  // the default material, the three shapes that exploded most often, coarse; a box
              // with the material every render job uses, straight and rotated
    return {{"box", 1e7, 0.3, 4, true},
            {"sphere", 1e7, 0.3, 4, false},
            {"torus", 1e7, 1.0, 4, true},
            {"box", 1e7, 0.3, 4, false, 0.1, 0.002},
            {"box", 1e7, 0.3, 4, true, 0.1, 0.002}};
  // Every shape at every E; height, resolution and rotation cycle so that each shape meets each
  // height, each resolution and both starts.
  const double heights[] = {0.1, 0.5, 2.0};
  const int across[] = {4, 8, 12};
  const double youngs[] = {1e4, 1e5, 1e6, 1e7, 1e8};
  std::vector<DropSpec> out;
  for (const Shape& s : kShapes)
    for (int k = 0; k < 5; ++k)
      out.push_back({s.name, youngs[k], heights[k % 3], across[(k + 1) % 3], k % 2 == 1});
  return out;
}

}  // namespace pba
