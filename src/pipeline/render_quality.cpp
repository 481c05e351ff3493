#include "pipeline/render_quality.h"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "geometry/mesh_check.h"
#include "geometry/mesh_loader.h"
#include "pipeline/atomic_write.h"
#include "pipeline/file_bytes.h"
#include "pipeline/frame_builder.h"
#include "pipeline/header_lines.h"
#include "pipeline/scene_builder.h"
#include "pipeline/sim_cache.h"
#include "render/splat_renderer.h"
#include "render/view_setup.h"
#include "sim/simulator.h"
#include "sim/state_archive.h"
#include "surface/surfel_deformer.h"
#include "util/error.h"

namespace pba {
namespace {

using Vec3 = Eigen::Vector3d;

// The placement the scene builder gives an object: rotation about x, then y, then z (degrees),
// then the translation to its position.
struct Placement {
  Eigen::Matrix3d r;
  Vec3 t;
  glm::vec3 point(const Vec3& local) const {
    const Vec3 p = r * local + t;
    return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  }
  glm::vec3 direction(const Vec3& local) const {
    const Vec3 d = (r * local).normalized();
    return {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z())};
  }
};

Placement placement(const ObjectSpec& o) {
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(o.rotation[2] * k, Vec3::UnitZ()) *
                             Eigen::AngleAxisd(o.rotation[1] * k, Vec3::UnitY()) *
                             Eigen::AngleAxisd(o.rotation[0] * k, Vec3::UnitX()))
                                .toRotationMatrix();
  return {r, Vec3(o.position[0], o.position[1], o.position[2])};
}

void add_triangle(SplatFrame& f, const Placement& at, const Vec3 (&p)[3], const Vec3 (&n)[3],
                  const glm::vec3 (&c)[3]) {
  for (int k = 0; k < 3; ++k) {
    f.triangle_vertices.push_back(at.point(p[k]));
    f.triangle_normals.push_back(at.direction(n[k]));
    f.triangle_colors.push_back(c[k]);
  }
}

// The mesh as the mesh solid samples it, placed: outward, bounding-box centre at the origin,
// scaled, rotated and moved to the object's position (world vertices).
struct PlacedMesh {
  TriangleMesh mesh;  // vertices in world space
  bool colored = false;
};

PlacedMesh placed_mesh(const ObjectSpec& o, const Placement& at) {
  PlacedMesh m{load_mesh(o.mesh)};
  orient_outward(m.mesh);
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& v : m.mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Vec3 centre = 0.5 * (lo + hi);
  for (Vec3& v : m.mesh.vertices) v = at.r * ((v - centre) * o.scale) + at.t;
  m.colored = m.mesh.colors.size() == m.mesh.vertices.size();
  return m;
}

// Its triangles with the sampler's normals: smooth, except across creases (> 60° from the face
// normal: the face normal).
void add_mesh(const PlacedMesh& m, const glm::vec3& color, SplatFrame& f) {
  const TriangleMesh& mesh = m.mesh;
  std::vector<Vec3> face(mesh.triangles.size()), vertex(mesh.vertices.size(), Vec3::Zero());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Vec3 n = (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                       .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    face[t] = n.normalized();
    for (int k = 0; k < 3; ++k) vertex[tri[k]] += n;
  }
  const Placement world{Eigen::Matrix3d::Identity(), Vec3::Zero()};
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    Vec3 p[3], n[3];
    glm::vec3 c[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = mesh.vertices[tri[k]];
      const Vec3 vn = vertex[tri[k]].normalized();
      n[k] = vn.dot(face[t]) > 0.5 ? vn : face[t];
      c[k] = m.colored
                 ? glm::vec3(mesh.colors[tri[k]][0], mesh.colors[tri[k]][1], mesh.colors[tri[k]][2])
                 : color;
    }
    add_triangle(f, world, p, n, c);
  }
}

// The mesh's vertices moved by the displacement field the surfels of body `body` follow, so
// that a deformed frame has a fair reference: the same field, drawn exactly.
void displace(const Simulator& sim, std::size_t body, TriangleMesh& mesh) {
  Surfels vertices;
  for (const Vec3& v : mesh.vertices) {
    vertices.center.push_back(v);
    vertices.axis_u.push_back(Vec3::UnitX());
    vertices.axis_v.push_back(Vec3::UnitY());
    vertices.color.push_back(Color::Zero());
    vertices.body.push_back(static_cast<std::uint16_t>(body));
  }
  const SurfelDeformer deformer(sim.phyxels(), sim.body_begin(), vertices);
  DeformedSurfels moved;
  deformer.deform(sim.phyxels(), sim.deformation_gradients(), vertices, moved);
  mesh.vertices = moved.center;
}

// Twelve flat triangles.
void add_box(const ObjectSpec& o, const Placement& at, const glm::vec3& color, SplatFrame& f) {
  const Vec3 h = 0.5 * Vec3(o.size[0], o.size[1], o.size[2]);
  const glm::vec3 c[3] = {color, color, color};
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-1.0, 1.0}) {
      Vec3 n = Vec3::Zero();
      n[axis] = side;
      // Two axes spanning the face, ordered so that u × v = n (counter-clockwise outside).
      Vec3 u = Vec3::Zero(), v = Vec3::Zero();
      u[(axis + 1) % 3] = h[(axis + 1) % 3];
      v[(axis + 2) % 3] = h[(axis + 2) % 3];
      if (side < 0) std::swap(u, v);
      const Vec3 centre = n.cwiseProduct(h);
      const Vec3 corners[4] = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
      const Vec3 normals[3] = {n, n, n};
      add_triangle(f, at, {corners[0], corners[1], corners[2]}, normals, c);
      add_triangle(f, at, {corners[0], corners[2], corners[3]}, normals, c);
    }
}

// Background of the mask renders: a colour no shaded object shows.
constexpr std::uint8_t kMaskBackground[3] = {255, 0, 255};

Image render(const SplatFrame& frame, const Scene& scene, int samples, bool mask,
             bool edge_aa = false) {
  RenderSettings s = scene.render;
  s.samples = samples;
  s.edge_antialiasing = edge_aa;
  if (mask) {
    s.ground = false;
    s.background = glm::vec3(1, 0, 1);
  }
  SplatRenderer renderer(s);
  return renderer.render(frame, scene.camera);
}

// Pixels set in exactly one mask, per pixel of the outline of `reference` (set pixels with an
// unset 4-neighbour).
double silhouette_error(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& ref,
                        int w, int h) {
  long differ = 0, outline = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      differ += (a[i] != 0) != (ref[i] != 0);
      if (!ref[i]) continue;
      const bool edge = x == 0 || y == 0 || x == w - 1 || y == h - 1 || !ref[i - 1] ||
                        !ref[i + 1] || !ref[i - w] || !ref[i + w];
      outline += edge;
    }
  return outline > 0 ? static_cast<double>(differ) / static_cast<double>(outline) : 0.0;
}

// The pixels within 2 px of an edge of the reference: a step of more than 12 luma levels to
// the right or lower neighbour (the outline against the ground or background, a box's edges
// between faces of different shading) where either pixel lies on the object.
std::vector<std::uint8_t> edge_band(const Image& reference,
                                    const std::vector<std::uint8_t>& object) {
  const int w = reference.width, h = reference.height;
  const std::vector<float> l = luma(reference);
  std::vector<std::uint8_t> not_near(object.size(), 1);
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      for (const size_t j : {i + 1, i + static_cast<size_t>(w)})
        if ((object[i] || object[j]) && std::abs(l[i] - l[j]) > 12.0f) not_near[i] = 0;
    }
  std::vector<std::uint8_t> band = erode(not_near, w, h, 2);
  for (std::uint8_t& v : band) v = !v;
  return band;
}

// At rest: every object a sphere, box or mesh. Deformed: every object an elastic mesh whose
// surfels follow the displacement field alone (no reference update, no multi surface).
bool has_reference(const JobSpec& job, int frame) {
  for (const ObjectSpec& o : job.objects) {
    const bool exact =
        o.shape == ShapeKind::Sphere || o.shape == ShapeKind::Box || o.shape == ShapeKind::Mesh;
    const bool displaced = o.shape == ShapeKind::Mesh && !o.material.plasticity &&
                           !o.material.melting && o.surface == SurfaceKind::Displacement;
    if (!(frame == 0 ? exact : displaced)) return false;
  }
  return true;
}

// Simulates to output frame `frame`, or reads the state `state_file` kept from such a run (its
// header: the frame and the physics keys); writes it after simulating.
void advance_or_read(Simulator& sim, FrameBuilder& builder, const JobSpec& job, int frame,
                     const std::string& state_file) {
  const std::string header = "pba-quality-state\nframe " + std::to_string(frame) + "\n" +
                             key_lines(physics_keys(job)) + "end\n";
  if (!state_file.empty() && std::filesystem::exists(state_file)) {
    const std::string file = read_file_bytes(state_file);
    // Another frame's or job's state is simulated again; the reader keeps a reference to bytes.
    if (file.compare(0, header.size(), header) == 0) {
      const std::string bytes = file.substr(header.size());
      StateReader reader(bytes, state_file);
      reader(sim, builder);
      if (!reader.done()) throw InputError(state_file + ": damaged state (delete it)");
      return;
    }
  }
  sim.advance_to(static_cast<double>(frame) / job.render.fps);
  if (state_file.empty()) return;
  StateWriter state;
  state(sim, builder);
  write_file_atomically(state_file, header + state.bytes(), "the quality bench's state");
}

}  // namespace

SplatFrame reference_frame(const JobSpec& job, const Simulator* deformed) {
  SplatFrame f;
  for (std::size_t index = 0; index < job.objects.size(); ++index) {
    const ObjectSpec& o = job.objects[index];
    const Placement at = placement(o);
    const glm::vec3 color(o.color[0], o.color[1], o.color[2]);
    switch (o.shape) {
      case ShapeKind::Sphere:
        f.sphere_centers.push_back(at.point(Vec3::Zero()));
        f.sphere_radii.push_back(static_cast<float>(o.size[0]));
        f.sphere_colors.push_back(color);
        break;
      case ShapeKind::Box:
        add_box(o, at, color, f);
        break;
      case ShapeKind::Mesh: {
        PlacedMesh m = placed_mesh(o, at);
        if (deformed) displace(*deformed, index, m.mesh);
        add_mesh(m, color, f);
        break;
      }
      default:
        throw InputError(
            o.loc, "object '" + o.name + "': no reference for this shape (sphere, box, mesh only)");
    }
  }
  return f;
}

QualityReport measure_quality(const JobSpec& job, int frame, int samples, bool clip,
                              std::optional<bool> edge_aa, const std::string& state_file,
                              bool probe) {
  const Scene scene = build_scene(job);
  Simulator sim(scene.sim);
  const Surfels no_colliders;
  FrameBuilder builder(sim, scene.surfels, no_colliders, job.render, object_colors(job),
                       scene.multi_surface);
  if (frame > 0) advance_or_read(sim, builder, job, frame, state_file);
  SplatFrame splats = builder.build(sim, sim.deformation_gradients());
  if (!clip) splats.clips.clear();
  const int n = samples > 0 ? samples : scene.render.samples;

  QualityReport q;
  q.splats = render(splats, scene, n, false, edge_aa.value_or(scene.render.edge_antialiasing));
  const int w = q.splats.width, h = q.splats.height;
  const std::vector<std::uint8_t> splat_mask =
      foreground_mask(render(splats, scene, 1, true), kMaskBackground);
  std::vector<std::uint8_t> object = splat_mask;
  if (has_reference(job, frame)) {
    const SplatFrame exact = reference_frame(job, frame > 0 ? &sim : nullptr);
    q.has_reference = true;
    q.reference = render(exact, scene, 16, false);
    object = foreground_mask(render(exact, scene, 1, true), kMaskBackground);
    q.silhouette_px = silhouette_error(splat_mask, object, w, h);
    q.outline_map = q.reference;
    for (size_t i = 0; i < object.size(); ++i) {
      const bool splat_only = splat_mask[i] && !object[i],
                 reference_only = !splat_mask[i] && object[i];
      q.splat_only_pixels += splat_only;
      q.reference_only_pixels += reference_only;
      if (!splat_only && !reference_only) continue;
      std::uint8_t* p = &q.outline_map.rgba[4 * i];
      p[0] = splat_only ? 255 : 0;
      p[1] = 0;
      p[2] = splat_only ? 0 : 255;
    }
  }
  q.box = mask_bounds(object, w, h, 8);
  if (q.has_reference) {
    q.psnr_db = psnr_db(q.splats, q.reference, q.box);
    q.ssim = ssim(q.splats, q.reference, q.box);
    const std::vector<std::uint8_t> band = edge_band(q.reference, object);
    q.edge_psnr_db = psnr_db(q.splats, q.reference, band);
    for (std::uint8_t v : band) q.edge_pixels += v;
  }
  // Inside: the object's mask eroded by 2 px, so that no 5×5 window of an outline pixel's
  // median reaches the background.
  const std::vector<std::uint8_t> inside = erode(object, w, h, 2);
  if (q.has_reference) q.inside_psnr_db = psnr_db(q.splats, q.reference, inside);
  for (std::uint8_t v : inside) q.inside_pixels += v;
  std::vector<std::uint8_t> marks;
  q.speckles = count_speckles(q.splats, inside, kSpeckleThreshold, &marks);
  if (q.has_reference)
    q.reference_speckles = count_speckles(q.reference, inside, kSpeckleThreshold);
  q.speckle_map = q.splats;
  for (size_t i = 0; i < marks.size(); ++i)
    if (marks[i]) {
      std::uint8_t* p = &q.speckle_map.rgba[4 * i];
      p[0] = 255;
      p[1] = p[2] = 0;
    }
  if (probe) {
    const View view = camera_view(scene.camera, frame_bounds(splats), w, h);
    const std::vector<float> l = luma(q.splats);
    const std::vector<float> ref = q.has_reference ? luma(q.reference) : std::vector<float>();
    for (size_t i = 0; i < marks.size(); ++i) {
      if (!marks[i]) continue;
      const int x = static_cast<int>(i) % w, y = static_cast<int>(i) / w;
      q.probes.push_back({x, y, l[i], ref.empty() ? 0 : ref[i], probe_pixel(splats, view, x, y)});
    }
    for (const DirectionalLight& light : scene.render.lights)
      q.light_directions.push_back(light.direction);
  }
  return q;
}

}  // namespace pba
