#include "job/job_parser.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "job/job_keys.h"
#include "job/table_reader.h"
#include "job/toml_prescan.h"
#include "util/output_paths.h"
#include "util/render_limits.h"
#include "util/text.h"

static_assert(TOML_EXCEPTIONS, "the job parser relies on toml::parse_error exceptions");

namespace pba {

namespace fs = std::filesystem;

namespace {

const std::initializer_list<std::pair<std::string_view, ShapeKind>> kShapes = {
    {"box", ShapeKind::Box},     {"sphere", ShapeKind::Sphere},   {"cylinder", ShapeKind::Cylinder},
    {"torus", ShapeKind::Torus}, {"capsule", ShapeKind::Capsule}, {"mesh", ShapeKind::Mesh}};

std::string_view shape_name(ShapeKind kind) {
  for (const auto& [name, value] : kShapes)
    if (value == kind) return name;
  return "?";
}

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Physically absurd values whose energies overflow (a velocity of 1e300 m/s) or that do not fit
// a float in the exports (a temperature of 1e300 K) are refused; docs/job-format.md lists them.
constexpr double kMaxTemperature = 1e6;       // K
constexpr double kMaxSpeed = 299792458;       // m/s, each velocity component
constexpr double kMaxAngularSpeed = 1e6;      // rad/s, each component
constexpr double kMaxAcceleration = 1e6;      // m/s^2, each gravity component
constexpr double kMaxSubstepsPerFrame = 1e6;  // an explicit time_step at render.fps

Range temperature_range() {
  return open_closed(0, kMaxTemperature);
}

std::string index_path(std::string_view name, std::size_t i) {
  return std::string(name) + "[" + std::to_string(i) + "]";
}

// === [simulation]

void read_simulation(TableReader& r, SimulationSpec& s) {
  s.duration = r.number("duration", s.duration, greater(0));
  s.time_step = r.number("time_step", s.time_step, at_least(0));
  s.cfl = r.number("cfl", s.cfl, open_closed(0, 0.9));
  s.gravity = r.vec3("gravity", s.gravity, closed(-kMaxAcceleration, kMaxAcceleration));
  s.seed =
      static_cast<std::uint64_t>(r.integer("seed", static_cast<std::int64_t>(s.seed), at_least(0)));
  s.air_temperature = r.number("air_temperature", s.air_temperature, temperature_range());
  s.contact_friction = r.number("contact_friction", s.contact_friction, at_least(0));
  s.air_heat_transfer = r.number("air_heat_transfer", s.air_heat_transfer, at_least(0));
  r.finish();
}

// === [[object]]

PlasticityParams read_plasticity(TableReader& r) {
  PlasticityParams p;
  p.yield = r.number("yield", p.yield, at_least(0));
  p.creep = r.number("creep", p.creep, greater(0));
  p.max = r.number("max", p.max, greater(0));
  p.flow = r.number("flow", p.flow, at_least(0));
  if (p.flow > 0 && !(p.flow < p.max))
    r.fail("flow", "expected 0 or less than max " + format_number(p.max) +
                       " (plastic strain is clamped to max, so it would never flow), got " +
                       format_number(p.flow));
  r.finish();
  return p;
}

// [object.material.heat] and [object.material.melting]; melting without heat gets the heat
// defaults (a melting object needs a temperature).
void read_heat_tables(TableReader& r, MaterialSpec& m) {
  if (const toml::table* t = r.table("heat")) {
    TableReader hr(*t, r.path_of("heat"), r.file());
    ThermalParams h;
    h.conductivity = hr.number("conductivity", h.conductivity, at_least(0));
    h.heat_capacity = hr.number("heat_capacity", h.heat_capacity, greater(0));
    h.temperature = hr.number("temperature", h.temperature, temperature_range());
    hr.finish();
    m.heat = h;
  }
  if (const toml::table* t = r.table("melting")) {
    TableReader mr(*t, r.path_of("melting"), r.file());
    MeltingParams g;
    g.start = mr.number("start", g.start, temperature_range());
    g.end = mr.number("end", g.end, open_closed(g.start, kMaxTemperature));
    g.liquid_stiffness = mr.number("liquid_stiffness", g.liquid_stiffness, closed(0, 1));
    g.viscosity = mr.number("viscosity", g.viscosity, at_least(0));
    g.bulk_modulus = mr.number("bulk_modulus", g.bulk_modulus, at_least(0));
    mr.finish();
    m.melting = g;
    if (!m.heat) m.heat = ThermalParams{};
  }
}

void read_material(TableReader& r, MaterialSpec& m) {
  m.density = r.number("density", m.density, greater(0));
  m.young = r.number("young", m.young, greater(0));
  m.poisson = r.number("poisson", m.poisson, half_open(0, 0.5));
  m.volume_stiffness = r.number("volume_stiffness", m.volume_stiffness, at_least(0));
  m.damping = r.number("damping", m.damping, at_least(0));
  m.hourglass = r.number("hourglass", m.hourglass, at_least(0));
  m.model = r.choice<ElasticModel>(
      "model", m.model, {{"stvk", ElasticModel::StVK}, {"neo_hookean", ElasticModel::NeoHookean}});
  if (const toml::table* t = r.table("plasticity")) {
    TableReader pr(*t, r.path_of("plasticity"), r.file());
    m.plasticity = read_plasticity(pr);
  }
  read_heat_tables(r, m);
  r.finish();
}

// Fails at `max_key` unless min < max in every component.
void check_ordered(TableReader& r, const Vec3d& min, const Vec3d& max, std::string_view max_key) {
  for (int i = 0; i < 3; ++i)
    if (!(min[i] < max[i]))
      r.fail(max_key, "expected each component greater than min " + format_vec(min) + ", got " +
                          format_vec(max));
}

PinSpec read_pin(TableReader& r) {
  PinSpec p;
  p.min = r.required_vec3("min");
  p.max = r.required_vec3("max");
  check_ordered(r, p.min, p.max, "max");
  p.mirror = std::string(r.choice<std::string_view>("mirror", p.mirror,
                                                    {{"none", "none"},
                                                     {"+x", "+x"},
                                                     {"-x", "-x"},
                                                     {"+y", "+y"},
                                                     {"-y", "-y"},
                                                     {"+z", "+z"},
                                                     {"-z", "-z"}}));
  r.finish();
  return p;
}

std::vector<double> read_size(TableReader& r, ShapeKind shape, const std::vector<double>& box) {
  switch (shape) {
    case ShapeKind::Box:
      if (!r.has("size")) return box;
      return r.numbers("size", 3, greater(0), "(extents x, y, z)");
    case ShapeKind::Sphere: {
      const toml::node* node = r.peek("size");
      if (node && (node->is_integer() || node->is_floating_point()))
        return {r.required_number("size", greater(0))};
      return r.numbers("size", 1, greater(0), "(radius) or a bare radius");
    }
    case ShapeKind::Cylinder:
      return r.numbers("size", 2, greater(0), "[radius, height]");
    case ShapeKind::Torus: {
      auto size = r.numbers("size", 2, greater(0), "[major radius, minor radius]");
      if (!(size[1] < size[0]))
        r.fail("size", "expected [major, minor] with minor < major, got [" +
                           format_number(size[0]) + ", " + format_number(size[1]) + "]");
      return size;
    }
    case ShapeKind::Capsule: {
      // The cylindrical part may be empty (a sphere), the radius may not.
      auto size = r.numbers("size", 2, at_least(0), "[radius, height]");
      if (!(size[0] > 0)) r.fail("size", "expected a radius > 0, got " + format_number(size[0]));
      return size;
    }
    case ShapeKind::Mesh:
      break;
  }
  return {};
}

std::string read_mesh_path(TableReader& r, const fs::path& job_dir) {
  const std::string written = r.required_string("mesh");
  const fs::path p(written);
  const std::string ext = lower_extension(p);
  if (ext != ".obj" && ext != ".ply")
    r.fail("mesh", "expected a path ending in .obj or .ply, got \"" + shorten(written) + "\"");
  const fs::path resolved = fs::absolute(p.is_absolute() ? p : job_dir / p).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(resolved, ec))
    r.fail("mesh", "expected an existing mesh file, got \"" + shorten(written) +
                       "\" (resolved to " + shorten(resolved.string(), 4 * kMaxShownChars) +
                       (fs::exists(resolved, ec) ? ", which is not a regular file)"
                                                 : ", which does not exist)"));
  return resolved.string();
}

ObjectSpec read_object(TableReader& r, std::size_t index, const fs::path& job_dir) {
  ObjectSpec o;
  o.loc = r.table_loc();
  o.name = r.string("name", "object" + std::to_string(index));
  o.shape = r.choice("shape", o.shape, kShapes);
  if (o.shape == ShapeKind::Mesh) {
    if (const toml::node* size = r.peek("size"))
      r.fail("size", "expected no size for shape \"mesh\" (use scale), got " + describe(*size));
    o.size.clear();
    o.mesh = read_mesh_path(r, job_dir);
    o.mesh_loc = r.loc_of_key("mesh");
    o.scale = r.number("scale", o.scale, greater(0));
  } else {
    const std::string shape = "\"" + std::string(shape_name(o.shape)) + "\"";
    if (r.has("mesh"))
      r.fail("mesh", "expected no mesh (only for shape = \"mesh\"), got shape " + shape);
    if (r.has("scale"))
      r.fail("scale",
             "expected no scale (only for shape = \"mesh\"; use size), got shape " + shape);
    o.size = read_size(r, o.shape, o.size);
  }
  o.position = r.vec3("position", o.position);
  o.rotation = r.vec3("rotation", o.rotation);
  o.velocity = r.vec3("velocity", o.velocity, closed(-kMaxSpeed, kMaxSpeed));
  o.angular_velocity =
      r.vec3("angular_velocity", o.angular_velocity, closed(-kMaxAngularSpeed, kMaxAngularSpeed));
  o.phyxel_spacing = r.number("phyxel_spacing", o.phyxel_spacing, greater(0));
  o.neighbors = static_cast<int>(r.integer("neighbors", o.neighbors, closed(6, 64)));
  o.surfel_spacing = r.number("surfel_spacing", o.surfel_spacing, at_least(0));
  o.surface =
      r.choice("surface", o.surface,
               {{"displacement", SurfaceKind::Displacement}, {"multi", SurfaceKind::Multi}});
  o.color = r.vec3("color", o.color, closed(0, 1));
  if (const toml::table* m = r.table("material")) {
    TableReader mr(*m, r.path_of("material"), r.file());
    read_material(mr, o.material);
  }
  const auto pins = r.tables("pin");
  for (std::size_t i = 0; i < pins.size(); ++i) {
    TableReader pr(*pins[i], index_path(r.path_of("pin"), i), r.file());
    o.pins.push_back(read_pin(pr));
  }
  r.finish();
  return o;
}

// === [[collider]]

ColliderSpec read_collider(TableReader& r) {
  ColliderSpec c;
  c.loc = r.table_loc();
  c.type = r.choice("type", c.type,
                    {{"plane", ColliderKind::Plane},
                     {"box", ColliderKind::Box},
                     {"sphere", ColliderKind::Sphere}});
  std::string_view context;
  switch (c.type) {
    case ColliderKind::Plane:
      c.point = r.vec3("point", c.point);
      c.normal = r.direction("normal", c.normal);
      context = "for a plane collider";
      break;
    case ColliderKind::Box:
      c.min = r.required_vec3("min");
      c.max = r.required_vec3("max");
      check_ordered(r, c.min, c.max, "max");
      context = "for a box collider";
      break;
    case ColliderKind::Sphere:
      c.center = r.vec3("center", c.center);
      c.radius = r.required_number("radius", greater(0));
      context = "for a sphere collider";
      break;
  }
  c.friction = r.number("friction", c.friction, at_least(0));
  c.restitution = r.number("restitution", c.restitution, closed(0, 1));
  c.temperature = r.optional_number("temperature", temperature_range());
  c.heat_transfer = r.number("heat_transfer", c.heat_transfer, at_least(0));
  r.finish(context);
  return c;
}

// === [camera], [[light]], [render], [output]

void read_camera(TableReader& r, CameraSpec& c) {
  c.position = r.vec3("position", c.position);
  c.target = r.vec3("target", c.target);
  c.up = r.direction("up", c.up);
  c.fov = r.number("fov", c.fov, open_interval(0, 180));
  const Vec3d view = {c.target[0] - c.position[0], c.target[1] - c.position[1],
                      c.target[2] - c.position[2]};
  if (view == Vec3d{0, 0, 0})
    r.fail("target", "expected a point other than camera.position, got " + format_vec(c.target));
  const Vec3d cross = {view[1] * c.up[2] - view[2] * c.up[1], view[2] * c.up[0] - view[0] * c.up[2],
                       view[0] * c.up[1] - view[1] * c.up[0]};
  const double view_length = std::sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
  const double sine =
      std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]) / view_length;
  if (sine < 1e-6)
    r.fail("up",
           "expected a direction not parallel to the view direction, got " + format_vec(c.up));
  r.finish();
}

LightSpec read_light(TableReader& r) {
  LightSpec l;
  l.direction = r.direction("direction", l.direction);
  l.color = r.vec3("color", l.color, closed(0, 1));
  l.intensity = r.number("intensity", l.intensity, at_least(0));
  r.finish();
  return l;
}

void read_render(TableReader& r, RenderSpec& s) {
  const Range size = closed(kMinImageSize, kMaxImageSize);
  s.width = static_cast<int>(r.integer("width", s.width, size));
  s.height = static_cast<int>(r.integer("height", s.height, size));
  s.fps = static_cast<int>(r.integer("fps", s.fps, closed(1, 240)));
  s.background = r.vec3("background", s.background, closed(0, 1));
  s.ground = r.boolean("ground", s.ground);
  s.shadows = r.boolean("shadows", s.shadows);
  s.samples = static_cast<int>(r.integer("samples", s.samples, closed(1, 16)));
  if (s.samples != 1 && s.samples != 4 && s.samples != 16)
    r.fail("samples", "expected 1, 4 or 16, got " + std::to_string(s.samples));
  if (s.samples > 1 && std::max(s.width, s.height) * (s.samples == 4 ? 2 : 4) > 16384)
    r.fail("samples", "expected width and height times " + std::string(s.samples == 4 ? "2" : "4") +
                          " to be at most 16384 pixels");
  s.edge_antialiasing = r.boolean("edge_antialiasing", s.edge_antialiasing);
  s.exposure = r.number("exposure", s.exposure, open_interval(0, 64));
  s.view = r.choice("view", s.view,
                    {{"surfels", RenderView::Surfels}, {"phyxels", RenderView::Phyxels}});
  s.phyxel_color = r.choice<std::string_view>("phyxel_color", s.phyxel_color,
                                              {{"object", "object"},
                                               {"strain", "strain"},
                                               {"detJ", "detJ"},
                                               {"speed", "speed"},
                                               {"plastic", "plastic"},
                                               {"temperature", "temperature"}});
  r.finish();
}

struct Codec {
  std::string_view name;
  std::string_view extension;
};
constexpr Codec kCodecs[] = {{"h264", ".mp4"}, {"ffv1", ".mkv"}};

void read_output(TableReader& r, OutputSpec& o) {
  o.video = r.string("video", o.video);
  o.frames = r.string("frames", o.frames);
  o.codec = r.choice<std::string_view>("codec", o.codec, {{"h264", "h264"}, {"ffv1", "ffv1"}});
  o.crf = static_cast<int>(r.integer("crf", o.crf, closed(0, 51)));
  o.preset = r.choice<std::string_view>("preset", o.preset,
                                        {{"ultrafast", "ultrafast"},
                                         {"superfast", "superfast"},
                                         {"veryfast", "veryfast"},
                                         {"faster", "faster"},
                                         {"fast", "fast"},
                                         {"medium", "medium"},
                                         {"slow", "slow"},
                                         {"slower", "slower"},
                                         {"veryslow", "veryslow"}});
  // Paths stay relative to the working directory; one that cannot be written is refused now.
  for (const auto& [key, problem] : {std::pair{"video", output_file_problem(o.video)},
                                     std::pair{"frames", output_dir_problem(o.frames)}})
    if (!problem.empty())
      r.fail(key, "expected a path that can be written, got \"" +
                      shorten(key == std::string_view("video") ? o.video : o.frames) +
                      "\": " + problem);
  if (!o.video.empty()) {
    for (const auto& codec : kCodecs)
      if (codec.name == o.codec && lower_extension(o.video) != codec.extension)
        r.fail("video", "expected a path ending in " + std::string(codec.extension) +
                            " for codec \"" + o.codec + "\", got \"" + shorten(o.video) + "\"");
  }
  r.finish();
}

// H.264 in 4:2:0 halves the chroma resolution, so both sizes must be even.
void check_even_size(TableReader& render, const RenderSpec& s, const OutputSpec& o) {
  if (o.video.empty() || o.codec != "h264") return;
  for (const auto& [key, value] : {std::pair{"width", s.width}, std::pair{"height", s.height}})
    if (value % 2 != 0)
      render.fail(key, "expected an even number for codec \"h264\" (4:2:0 chroma), got " +
                           std::to_string(value));
}

// frame_count() is an int: a duration of 1e300 s must be an error, not an overflow.
constexpr double kMaxFrames = 1e7;
void check_frame_count(TableReader& root, const JobSpec& job) {
  const double frames = job.simulation.duration * job.render.fps;
  if (frames <= kMaxFrames) return;
  const toml::table* t = root.table("simulation");
  if (!t) return;  // the default duration is short
  TableReader r(*t, "simulation", root.file());
  r.fail("duration", "expected at most " + format_number(kMaxFrames / job.render.fps) +
                         " s (10^7 frames at render.fps = " + std::to_string(job.render.fps) +
                         "), got " + format_number(job.simulation.duration));
}

// A time step so small that a frame needs more substeps than a long can count is an error, not
// an overflow (the CFL step has a guard of its own in the simulator).
void check_substeps(TableReader& root, const JobSpec& job) {
  const double dt = job.simulation.time_step;
  if (!(dt > 0)) return;
  const double substeps = 1.0 / (job.render.fps * dt);
  if (substeps <= kMaxSubstepsPerFrame) return;
  TableReader r(*root.table("simulation"), "simulation", root.file());
  r.fail("time_step", "expected at least " +
                          format_number(1.0 / (kMaxSubstepsPerFrame * job.render.fps)) +
                          " s (at most " + format_limit(kMaxSubstepsPerFrame) +
                          " substeps per frame at render.fps = " + std::to_string(job.render.fps) +
                          "), got " + format_number(dt));
}

}  // namespace

JobSpec parse_job(std::string_view toml_text, const std::string& path,
                  const std::vector<Override>& overrides) {
  prescan_toml(toml_text, path);  // keeps toml++ 3.3.0 away from its undefined behaviour
  toml::table root_table;
  try {
    root_table = toml::parse(toml_text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(loc_of(e.source(), path),
                     "TOML syntax error: " + shorten(e.description(), 4 * kMaxShownChars));
  }
  apply_overrides(root_table, overrides);
  const fs::path job_dir = fs::path(path).parent_path();

  JobSpec job;
  job.path = path;
  job.keys = flatten_keys(root_table);
  TableReader root(root_table, "", path);

  if (const toml::table* t = root.table("simulation")) {
    TableReader r(*t, "simulation", path);
    read_simulation(r, job.simulation);
  }

  const auto objects = root.tables("object");
  if (objects.empty()) root.fail("object", "expected at least one [[object]] table, got none");
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    TableReader r(*objects[i], index_path("object", i), path);
    job.objects.push_back(read_object(r, i, job_dir));
    const auto [it, inserted] = names.emplace(job.objects.back().name, i);
    if (!inserted)
      r.fail("name", "expected a unique object name, got \"" + shorten(it->first) +
                         "\" (also the name of object[" + std::to_string(it->second) + "])");
  }

  const auto colliders = root.tables("collider");
  for (std::size_t i = 0; i < colliders.size(); ++i) {
    TableReader r(*colliders[i], index_path("collider", i), path);
    job.colliders.push_back(read_collider(r));
  }

  if (const toml::table* t = root.table("camera")) {
    TableReader r(*t, "camera", path);
    read_camera(r, job.camera);
  }

  const auto lights = root.tables("light");
  if (lights.size() > static_cast<std::size_t>(kMaxLights))
    throw InputError(loc_of(*lights[kMaxLights], path),
                     index_path("light", kMaxLights) + ": at most " + std::to_string(kMaxLights) +
                         " lights, got " + std::to_string(lights.size()));
  for (std::size_t i = 0; i < lights.size(); ++i) {
    TableReader r(*lights[i], index_path("light", i), path);
    job.lights.push_back(read_light(r));
  }
  if (job.lights.empty()) {
    // No [[light]]: one default light, normalised like a written one.
    LightSpec l;
    const Vec3d d = l.direction;
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    l.direction = {d[0] / n, d[1] / n, d[2] / n};
    job.lights.push_back(l);
  }

  // [render] and [output] are checked together (codec constraints on the frame size).
  static const toml::table empty_table;
  const toml::table* render_table = root.table("render");
  TableReader render(render_table ? *render_table : empty_table, "render", path);
  read_render(render, job.render);
  if (const toml::table* t = root.table("output")) {
    TableReader r(*t, "output", path);
    read_output(r, job.output);
  }
  check_even_size(render, job.render, job.output);
  check_frame_count(root, job);
  check_substeps(root, job);

  root.finish();
  return job;
}

std::string read_job_text(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError(FileLoc{path}, "cannot read job file: it is a directory");
  // A job file is small; a huge one (512 MB of NULs) is refused before it is read.
  const auto bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxJobFileBytes)
    throw InputError(FileLoc{path}, "cannot read job file: it has " + std::to_string(bytes) +
                                        " bytes, more than the limit of " +
                                        std::to_string(kMaxJobFileBytes));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(FileLoc{path}, std::string("cannot read job file: ") +
                                        (errno ? std::strerror(errno) : "cannot open"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(FileLoc{path}, "cannot read job file: read error");
  return text.str();
}

JobSpec load_job(const std::string& path, const std::vector<Override>& overrides) {
  return parse_job(read_job_text(path), path, overrides);
}

}  // namespace pba
