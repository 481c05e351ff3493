#include "pipeline/scene_builder.h"

#include <Eigen/Geometry>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <sstream>

#include "geometry/mesh_loader.h"
#include "geometry/solid.h"
#include "geometry/volume_sampler.h"
#include "pipeline/resource_estimate.h"
#include "sim/clamp_mirror.h"
#include "util/error.h"
#include "util/text.h"

namespace pba {

namespace {

Vec3 vec(const Vec3d& a) {
  return Vec3(a[0], a[1], a[2]);
}

// Clamp ghosts of the pins with a mirror face (docs/physics.md "The clamp"): the pinned phyxels
// of that box mirror the body through the face. `spacing`: the phyxel lattice's cell edge.
void add_clamp_ghosts(const ObjectSpec& o, double spacing, BodySetup& body) {
  std::vector<std::uint8_t> taken(body.rest.size(), 0);
  for (std::size_t k = 0; k < o.pins.size(); ++k) {
    const PinSpec& pin = o.pins[k];
    if (pin.mirror == "none") continue;
    const Vec3 lo = vec(pin.min), hi = vec(pin.max);
    const int axis = pin.mirror[1] - 'x';
    const double sign = pin.mirror[0] == '+' ? 1.0 : -1.0;
    Vec3 normal = Vec3::Zero(), point = 0.5 * (lo + hi);
    normal[axis] = sign;
    point[axis] = sign > 0 ? hi[axis] : lo[axis];
    const ClampGhosts g = clamp_ghosts(body.rest, body.pinned, point, normal, spacing);
    std::size_t added = 0;
    for (std::size_t i = 0; i < g.ghost.size(); ++i) {
      const Vec3& x = body.rest[g.ghost[i]];
      if (taken[g.ghost[i]] || !(x.array() >= lo.array()).all() || !(x.array() <= hi.array()).all())
        continue;
      taken[g.ghost[i]] = 1, ++added;
      body.ghosts.ghost.push_back(g.ghost[i]);
      for (std::uint32_t e = g.offset[i]; e < g.offset[i + 1]; ++e)
        body.ghosts.source.push_back(g.source[e]), body.ghosts.weight.push_back(g.weight[e]);
      body.ghosts.offset.push_back(static_cast<std::uint32_t>(body.ghosts.source.size()));
    }
    if (added == 0)
      throw InputError(o.loc, "object '" + o.name + "': pin[" + std::to_string(k) +
                                  "].mirror: no phyxel of the box has free phyxels around its "
                                  "image through the " +
                                  pin.mirror + " face (is the body on that side of the box?)");
  }
}
glm::vec3 gvec(const Vec3d& a) {
  return glm::vec3(static_cast<float>(a[0]), static_cast<float>(a[1]), static_cast<float>(a[2]));
}

// Surface area of the primitive or of the scaled mesh, for the memory estimate.
double mesh_area(const TriangleMesh& m, double scale) {
  double a = 0;
  for (const auto& t : m.triangles)
    a += 0.5 *
         (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a * scale * scale;
}
double primitive_area(const ObjectSpec& o) {
  const auto& s = o.size;
  const double pi = std::numbers::pi;
  switch (o.shape) {
    case ShapeKind::Box:
      return 2 * (s[0] * s[1] + s[1] * s[2] + s[2] * s[0]);
    case ShapeKind::Sphere:
      return 4 * pi * s[0] * s[0];
    case ShapeKind::Cylinder:
      return 2 * pi * s[0] * (s[0] + s[1]);
    case ShapeKind::Torus:
      return 4 * pi * pi * s[0] * s[1];
    case ShapeKind::Capsule:
      return 2 * pi * s[0] * (2 * s[0] + s[1]);
    case ShapeKind::Mesh:
      break;
  }
  return 0;
}

// `key` ("object[0].mesh") names the job key in mesh errors.
std::unique_ptr<Solid> make_solid(const ObjectSpec& o, const std::string& key, double* area) {
  const auto& s = o.size;
  *area = primitive_area(o);
  switch (o.shape) {
    case ShapeKind::Box:
      return make_box(Vec3(s[0], s[1], s[2]));
    case ShapeKind::Sphere:
      return make_sphere(s[0]);
    case ShapeKind::Cylinder:
      return make_cylinder(s[0], s[1]);
    case ShapeKind::Torus:
      return make_torus(s[0], s[1]);
    case ShapeKind::Capsule:
      return make_capsule(s[0], s[1]);
    case ShapeKind::Mesh:
      try {
        TriangleMesh mesh = load_mesh(o.mesh);
        *area = mesh_area(mesh, o.scale);
        return make_mesh_solid(std::move(mesh), o.scale, o.mesh);
      } catch (const InputError& e) {
        // The mesh's own file and line stay in the message; the job's place comes first.
        throw InputError(o.mesh_loc, key + ": " + e.what());
      }
  }
  throw InternalError("unknown shape");
}

// Rotation by the job's angles: about x, then y, then z (degrees).
Mat3 rotation(const Vec3d& deg) {
  const double k = std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(deg[2] * k, Vec3::UnitZ()) *
          Eigen::AngleAxisd(deg[1] * k, Vec3::UnitY()) *
          Eigen::AngleAxisd(deg[0] * k, Vec3::UnitX()))
      .toRotationMatrix();
}

std::uint64_t object_seed(std::uint64_t job_seed, std::size_t index, std::uint64_t salt) {
  std::uint64_t x = job_seed * 0x9E3779B97F4A7C15ull + index * 0xBF58476D1CE4E5B9ull + salt;
  x ^= x >> 31;
  return x * 0x94D049BB133111EBull;
}

Collider collider(const ColliderSpec& c) {
  Collider out;
  out.shape = c.type == ColliderKind::Plane ? Collider::Shape::Plane
              : c.type == ColliderKind::Box ? Collider::Shape::Box
                                            : Collider::Shape::Sphere;
  out.point = vec(c.point);
  out.normal = vec(c.normal).normalized();
  out.min = vec(c.min);
  out.max = vec(c.max);
  out.center = vec(c.center);
  out.radius = c.radius;
  out.friction = c.friction;
  out.restitution = c.restitution;
  return out;
}

// Surfels from surface samples of `solid` placed by rotation r and translation t; splat radii
// for hole-free coverage, shortened along directions of high convex curvature; the sample's own
// colour where the mesh has one, else `color`; clip lines where a splat reaches over one of the
// solid's sharp edges, past its convex patch's faces or past a thin rim of its surface.
void append_surfels(const Solid& solid, const std::vector<SurfacePoint>& samples, const Mat3& r,
                    const Vec3& t, const Color& color, std::size_t body, Surfels& out) {
  std::vector<Vec3> centers;
  for (const SurfacePoint& s : samples) centers.push_back(r * s.position + t);
  const std::vector<double> radii = coverage_radii(centers);
  std::vector<Vec3> normals;
  for (const SurfacePoint& s : samples) normals.push_back(r * s.normal);
  std::vector<Vec3> axis_u, axis_v;
  std::vector<double> inset;
  curvature_limited_axes(centers, normals, radii, CurvatureLimit{}, axis_u, axis_v, &inset);
  // Secant splats: each centre sunk by (most of) its rim height, so the rim meets the surface
  // instead of standing out of it past the outline.
  const std::vector<Vec3> points = centers;
  for (std::size_t k = 0; k < centers.size(); ++k) centers[k] -= inset[k] * normals[k];
  std::vector<ClipLines> clips(samples.size(),
                               ClipLines{Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()});
  // Each splat's lines are its own (the face search is the set-up's costly part on a mesh).
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t pk = 0; pk < static_cast<std::ptrdiff_t>(samples.size()); ++pk) {
    const auto k = static_cast<std::size_t>(pk);
    const SurfacePoint& p = samples[k];
    // The splat's quad reaches past its disc by the prefilter's stretch: two radii.
    const std::vector<ClipPlane> planes = solid.sharp_edges(p.position, p.normal, 2 * radii[k]);
    const Vec3 c = p.position - inset[k] * p.normal, u = r.transpose() * axis_u[k],
               v = r.transpose() * axis_v[k];
    for (std::size_t j = 0; j < std::min<std::size_t>(planes.size(), 2); ++j)
      clips[k][j] = clip_line(c, u, v, planes[j].m, planes[j].h);
    const FaceClip face;
    add_face_clip_lines(c, u, v, radii[k],
                        solid.supporting_faces(p.position, face.reach * radii[k]), face, clips[k]);
  }
  add_rim_clip_lines(points, axis_u, axis_v, radii, RimClip{}, clips);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const SurfacePoint& p = samples[k];
    const Vec3 &u = axis_u[k], &v = axis_v[k];
    const ClipLines& clip = clips[k];
    out.center.push_back(centers[k]);
    out.axis_u.push_back(u);
    out.axis_v.push_back(v);
    out.color.push_back(p.has_color ? p.color : color);
    out.body.push_back(static_cast<std::uint16_t>(body));
    out.clip.push_back(clip);
  }
}

double surfel_spacing(const ObjectSpec& o) {
  return o.surfel_spacing > 0 ? o.surfel_spacing : o.phyxel_spacing / 3.0;
}

void add_object(const JobSpec& job, std::size_t index, const Solid* solid, bool surfels,
                Scene& scene) {
  const ObjectSpec& o = job.objects[index];
  const Mat3 r = rotation(o.rotation);
  const Vec3 t = vec(o.position), v0 = vec(o.velocity), w0 = vec(o.angular_velocity);

  BodySetup body;
  body.name = o.name;
  body.material = o.material;  // the spec's numeric part is the simulator's MaterialParams
  body.thermal = o.material.heat;
  body.melting = o.material.melting;
  body.neighbors = o.neighbors;
  body.solid_volume = solid->volume();
  const VolumeSamples sampled = [&] {
    try {
      return sample_volume(*solid, o.phyxel_spacing);
    } catch (const InputError& e) {  // the sampler knows no job: name the object
      throw InputError(o.loc, "object '" + shorten(o.name) + "': " + e.what());
    }
  }();
  const std::vector<Vec3>& local = sampled.position;
  if (local.size() < 5) {
    std::ostringstream m;
    m << "object '" << o.name << "': only " << local.size() << " phyxels at phyxel_spacing "
      << o.phyxel_spacing << " m; the object needs a smaller spacing";
    throw InputError(o.loc, m.str());
  }
  ObjectSummary summary{o.name, local.size(),      0,
                        0,      body.solid_volume, o.material.density * body.solid_volume};
  for (const Vec3& x : local) {
    const Vec3 rel = r * x;
    body.rest.push_back(rel + t);
    body.velocity.push_back(v0 + w0.cross(rel));
  }
  body.volume = sampled.volume;
  body.pinned.assign(body.rest.size(), 0);
  for (std::size_t k = 0; k < o.pins.size(); ++k) {
    const Vec3 lo = vec(o.pins[k].min), hi = vec(o.pins[k].max);
    std::size_t held = 0;
    for (std::size_t i = 0; i < body.rest.size(); ++i) {
      const Vec3& x = body.rest[i];
      if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all()) {
        body.pinned[i] = 1;
        body.velocity[i].setZero();
        ++held;
      }
    }
    if (held == 0)
      throw InputError(o.loc, "object '" + o.name + "': pin[" + std::to_string(k) +
                                  "] box holds no phyxels of the object");
    summary.pinned += held;
  }
  add_clamp_ghosts(o, sampled.cell.maxCoeff(), body);

  if (surfels) {
    const std::vector<SurfacePoint> samples =
        solid->sample_surface(surfel_spacing(o), object_seed(job.simulation.seed, index, 2));
    append_surfels(*solid, samples, r, t, Color(o.color[0], o.color[1], o.color[2]), index,
                   scene.surfels);
    summary.surfels = samples.size();
  }
  scene.multi_surface.push_back(o.surface == SurfaceKind::Multi);
  scene.objects.push_back(summary);
  scene.sim.bodies.push_back(std::move(body));
}

// Box and sphere colliders are drawn as static surfels (the plane is the ground).
void add_collider_surfels(const ColliderSpec& c, std::uint64_t seed, Surfels& out) {
  std::unique_ptr<Solid> solid;
  Vec3 centre;
  if (c.type == ColliderKind::Box) {
    solid = make_box(vec(c.max) - vec(c.min));
    centre = 0.5 * (vec(c.min) + vec(c.max));
  } else if (c.type == ColliderKind::Sphere) {
    solid = make_sphere(c.radius);
    centre = vec(c.center);
  } else {
    return;
  }
  const Aabb b = solid->bounds();
  const double spacing = std::clamp((b.max - b.min).minCoeff() / 12.0, 0.002, 0.02);
  const std::vector<SurfacePoint> samples = solid->sample_surface(spacing, seed);
  append_surfels(*solid, samples, Mat3::Identity(), centre, Color(0.55f, 0.56f, 0.58f), 0, out);
}

}  // namespace

double lowest_rest_y(const SimulationSetup& sim) {
  double lowest = INFINITY;
  for (const BodySetup& b : sim.bodies)
    for (const Vec3& x : b.rest) lowest = std::min(lowest, x.y());
  return lowest;
}

void set_render_view(const JobSpec& job, double ground_y, RenderSettings& rs, Camera& camera) {
  rs.width = job.render.width;
  rs.height = job.render.height;
  rs.background = gvec(job.render.background);
  rs.shadows = job.render.shadows;
  rs.samples = job.render.samples;
  rs.edge_antialiasing = job.render.edge_antialiasing;
  rs.exposure = static_cast<float>(job.render.exposure);
  rs.ground = job.render.ground;
  // The ground is drawn at the first upward-facing plane collider, else under the lowest phyxel.
  bool found = false;
  for (const ColliderSpec& c : job.colliders) {
    if (c.type == ColliderKind::Plane && vec(c.normal).normalized().y() > 0.7) {
      rs.ground_point = gvec(c.point);
      rs.ground_normal = glm::normalize(gvec(c.normal));
      found = true;
      break;
    }
  }
  if (!found) {
    rs.ground_point = glm::vec3(0, static_cast<float>(ground_y), 0);
    rs.ground_normal = glm::vec3(0, 1, 0);
  }
  for (const LightSpec& l : job.lights)
    rs.lights.push_back({gvec(l.direction), gvec(l.color), static_cast<float>(l.intensity)});
  camera.position = gvec(job.camera.position);
  camera.target = gvec(job.camera.target);
  camera.up = gvec(job.camera.up);
  camera.fov_y_degrees = static_cast<float>(job.camera.fov);
}

namespace {
std::vector<ObjectExtent> extents_of(const JobSpec& job,
                                     std::vector<std::unique_ptr<Solid>>& solids) {
  std::vector<ObjectExtent> extents;
  for (std::size_t i = 0; i < job.objects.size(); ++i) {
    const ObjectSpec& o = job.objects[i];
    double area = 0;
    solids.push_back(make_solid(o, "object[" + std::to_string(i) + "].mesh", &area));
    extents.push_back({o.name, solids.back()->volume(), area, o.phyxel_spacing, surfel_spacing(o),
                       o.material.damping > 0, o.material.hourglass > 0,
                       o.material.damping > 0 || o.material.plasticity || o.material.melting});
  }
  return extents;
}
}  // namespace

std::vector<ObjectExtent> object_extents(const JobSpec& job) {
  std::vector<std::unique_ptr<Solid>> solids;
  return extents_of(job, solids);
}

Scene build_scene(const JobSpec& job, bool render, bool surfels) {
  // Every solid first (meshes are loaded and checked), then the memory estimate, and only then
  // the sampling, which is what a too-fine spacing would make gigantic.
  std::vector<std::unique_ptr<Solid>> solids;
  const std::vector<ObjectExtent> extents = extents_of(job, solids);
  check_memory(
      estimate_resources(extents, job.render.width, job.render.height * job.render.samples, render),
      available_memory(render), job.path);

  Scene scene;
  scene.sim.gravity = vec(job.simulation.gravity);
  scene.sim.time_step = job.simulation.time_step;
  scene.sim.cfl = job.simulation.cfl;
  scene.sim.contact_friction = job.simulation.contact_friction;
  scene.sim.air_temperature = job.simulation.air_temperature;
  scene.sim.air_heat_transfer = job.simulation.air_heat_transfer;
  for (std::size_t i = 0; i < job.objects.size(); ++i)
    add_object(job, i, solids[i].get(), surfels, scene);
  for (std::size_t k = 0; k < job.colliders.size(); ++k) {
    scene.sim.colliders.push_back(collider(job.colliders[k]));
    if (const auto& t = job.colliders[k].temperature)
      scene.sim.collider_heat.push_back({k, *t, job.colliders[k].heat_transfer});
    if (surfels)
      add_collider_surfels(job.colliders[k], object_seed(job.simulation.seed, k, 3),
                           scene.static_surfels);
  }
  set_render_view(job, lowest_rest_y(scene.sim), scene.render, scene.camera);
  return scene;
}

}  // namespace pba
