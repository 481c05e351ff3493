// A solid bounded by a closed triangle mesh: inside test by the generalized winding number
// (winding_number.h), answered in O(1) away from the surface by a cell grid (inside_grid.h)
// and exactly near it; volume = signed volume, surface samples by area-weighted candidates and
// Poisson-disk elimination with smooth (vertex-interpolated) normals and interpolated vertex
// colours; its convex creases clip the splats near them (sharp_edges), and so do the faces of
// its convex patches (supporting_faces).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "geometry/inside_grid.h"
#include "geometry/mesh_check.h"
#include "geometry/poisson_disk.h"
#include "geometry/solid.h"
#include "geometry/winding_number.h"
#include "util/error.h"
#include "util/point_index.h"

namespace pba {
namespace {

class MeshSolid final : public Solid {
 public:
  explicit MeshSolid(TriangleMesh mesh)
      : mesh_(std::move(mesh)),
        winding_(mesh_),
        grid_(mesh_, winding_),
        volume_(signed_volume(mesh_)) {
    bounds_ = {Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
    for (const Eigen::Vector3d& v : mesh_.vertices) {
      bounds_.min = bounds_.min.cwiseMin(v);
      bounds_.max = bounds_.max.cwiseMax(v);
    }
    double area = 0.0;
    cumulative_area_.reserve(mesh_.triangles.size());
    for (const Eigen::Vector3i& t : mesh_.triangles) {
      const Eigen::Vector3d n = (mesh_.vertices[t[1]] - mesh_.vertices[t[0]])
                                    .cross(mesh_.vertices[t[2]] - mesh_.vertices[t[0]]);
      area += 0.5 * n.norm();
      cumulative_area_.push_back(area);
      normals_.push_back(n.normalized());
      // Area-weighted vertex normals (the cross product's length is twice the area).
      vertex_normals_.resize(mesh_.vertices.size(), Eigen::Vector3d::Zero());
      for (int k = 0; k < 3; ++k) vertex_normals_[t[k]] += n;
    }
    for (Eigen::Vector3d& vn : vertex_normals_) vn.normalize();
    for (const Eigen::Vector3i& t : mesh_.triangles) {
      const Eigen::Vector3d c =
          (mesh_.vertices[t[0]] + mesh_.vertices[t[1]] + mesh_.vertices[t[2]]) / 3.0;
      double radius = 0;
      for (int k = 0; k < 3; ++k) radius = std::max(radius, (mesh_.vertices[t[k]] - c).norm());
      face_centre_.push_back(c);
      face_radius_.push_back(radius);
      max_face_radius_ = std::max(max_face_radius_, radius);
    }
    face_index_ = std::make_unique<PointIndex>(face_centre_);
    find_creases();
  }

  // Smooth shading normal: the corners' normals interpolated across the face, a corner's normal
  // being its vertex normal, or the face normal where that is more than 60 degrees away (a
  // crease: the vertex normal split there, as a renderer splits it). The reference picture of
  // docs/render-quality.md shades the triangles with the same corners.
  Eigen::Vector3d shading_normal(std::size_t f, double w0, double w1, double w2) const {
    const Eigen::Vector3i& t = mesh_.triangles[f];
    auto corner = [&](int k) -> const Eigen::Vector3d& {
      const Eigen::Vector3d& vn = vertex_normals_[t[k]];
      return vn.dot(normals_[f]) > 0.5 ? vn : normals_[f];
    };
    const Eigen::Vector3d n = (w0 * corner(0) + w1 * corner(1) + w2 * corner(2)).normalized();
    return n.allFinite() ? n : normals_[f];
  }

  // The plane of the face across each convex crease within `reach` of p, nearest first; the
  // sample lies on the side whose face normal is closer to n.
  std::vector<ClipPlane> sharp_edges(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                     double reach) const override {
    std::vector<std::pair<double, ClipPlane>> near;
    for (const Crease& c : creases_) {
      const Eigen::Vector3d ab = c.b - c.a;
      const double s = std::clamp((p - c.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const double d = (c.a + s * ab - p).norm();
      if (d >= reach) continue;
      // Only a sample shaded flat (its face's own normal, as the sampler gives it at a crease)
      // is a plane that ends at the edge; a smooth one rounds it.
      const bool first = n.dot(c.n[0]) >= n.dot(c.n[1]);
      if (n.dot(c.n[first ? 0 : 1]) < 1.0 - 1e-9) continue;
      const Eigen::Vector3d& m = c.n[first ? 1 : 0];
      const bool seen = std::any_of(near.begin(), near.end(), [&](const auto& q) {
        return q.second.m.dot(m) > 1.0 - 1e-9 && std::abs(q.second.h - m.dot(c.a)) < 1e-9;
      });
      if (!seen) near.push_back({d, {m, m.dot(c.a)}});
    }
    std::sort(near.begin(), near.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<ClipPlane> planes;
    for (const auto& q : near) planes.push_back(q.second);
    return planes;
  }

  // The faces within `reach` of p whose planes have every vertex of those faces behind them
  // (to a thousandth of the reach): the facets of a convex patch, as at the ear's thin tip.
  std::vector<ClipPlane> supporting_faces(const Eigen::Vector3d& p, double reach) const override {
    // Candidates by their centres (a face within reach has its centre within reach plus the
    // largest face radius; a hair more against rounding), ascending, as a scan over every face
    // gives them.
    std::vector<std::uint32_t> candidates;
    face_index_->within(p, (reach + max_face_radius_) * (1 + 1e-9), PointIndex::kNone, candidates);
    std::vector<std::size_t> near;
    for (std::uint32_t f : candidates)
      if ((p - face_centre_[f]).norm() < face_radius_[f] + reach && distance_to_face(f, p) < reach)
        near.push_back(f);
    // The local surface: the vertices of the faces within reach.
    std::vector<int> verts;
    for (std::size_t f : near)
      for (int k = 0; k < 3; ++k) verts.push_back(mesh_.triangles[f][k]);
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    const double tol = 1e-3 * reach;
    std::vector<ClipPlane> planes;
    for (std::size_t f : near) {
      const Eigen::Vector3d& m = normals_[f];
      const double h = m.dot(mesh_.vertices[mesh_.triangles[f][0]]);
      const bool supporting = std::all_of(
          verts.begin(), verts.end(), [&](int v) { return m.dot(mesh_.vertices[v]) <= h + tol; });
      if (supporting) planes.push_back({m, h});
    }
    return planes;
  }

  bool contains(const Eigen::Vector3d& p) const override {
    if ((p.array() < bounds_.min.array()).any() || (p.array() > bounds_.max.array()).any())
      return false;
    const InsideGrid::State state = grid_.classify(p);
    if (state != InsideGrid::kSurface) return state == InsideGrid::kInside;
    return winding_(p) > 0.5;
  }
  Aabb bounds() const override { return bounds_; }
  double volume() const override { return volume_; }

  std::vector<SurfacePoint> sample_surface(double spacing, std::uint64_t seed) const override {
    const double area = cumulative_area_.back();
    const bool has_color = mesh_.colors.size() == mesh_.vertices.size();
    return poisson_disk_sample(area, spacing, seed, [&](Random& rng) {
      const double u = rng.uniform() * area;
      const std::size_t f = std::min<std::size_t>(
          std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), u) -
              cumulative_area_.begin(),
          cumulative_area_.size() - 1);
      // Area-uniform barycentric coordinates.
      const double s = std::sqrt(rng.uniform()), r = rng.uniform();
      const double w0 = 1.0 - s, w1 = s * (1.0 - r), w2 = s * r;
      const Eigen::Vector3i& t = mesh_.triangles[f];
      SurfacePoint p;
      p.position =
          w0 * mesh_.vertices[t[0]] + w1 * mesh_.vertices[t[1]] + w2 * mesh_.vertices[t[2]];
      p.normal = shading_normal(f, w0, w1, w2);
      if (has_color) {
        p.color = static_cast<float>(w0) * mesh_.colors[t[0]] +
                  static_cast<float>(w1) * mesh_.colors[t[1]] +
                  static_cast<float>(w2) * mesh_.colors[t[2]];
        p.has_color = true;
      }
      return p;
    });
  }

 private:
  // An edge whose two faces' normals differ by more than 60° (the sampler's crease, where the
  // shading normal is the face's own) and that is convex: each face's splats end at the other
  // face's plane (clip lines, as a box's edges).
  struct Crease {
    Eigen::Vector3d a, b;
    Eigen::Vector3d n[2];
  };
  void find_creases() {
    std::map<std::pair<int, int>, std::size_t> first_face;  // edge -> the face seen first
    for (std::size_t f = 0; f < mesh_.triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int i = mesh_.triangles[f][k], j = mesh_.triangles[f][(k + 1) % 3];
        const auto [it, fresh] = first_face.try_emplace({std::min(i, j), std::max(i, j)}, f);
        if (fresh) continue;
        const std::size_t g = it->second;
        const Eigen::Vector3d &a = mesh_.vertices[i], &b = mesh_.vertices[j];
        if (normals_[f].dot(normals_[g]) >= 0.5) continue;
        // Convex: the far vertex of face f lies below face g's plane.
        const Eigen::Vector3i& t = mesh_.triangles[f];
        const int far = t[0] != i && t[0] != j ? t[0] : t[1] != i && t[1] != j ? t[1] : t[2];
        if (normals_[g].dot(mesh_.vertices[far] - a) >= 0) continue;
        creases_.push_back({a, b, {normals_[f], normals_[g]}});
      }
  }

  // Distance from p to face f.
  double distance_to_face(std::size_t f, const Eigen::Vector3d& p) const {
    const Eigen::Vector3i& t = mesh_.triangles[f];
    const Eigen::Vector3d &a = mesh_.vertices[t[0]], &b = mesh_.vertices[t[1]],
                          &c = mesh_.vertices[t[2]];
    // Ericson, Real-Time Collision Detection 5.1.5: the closest point by Voronoi regions.
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return ap.norm();
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return bp.norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return cp.norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
      return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
    const double denom = 1.0 / (va + vb + vc);
    return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
  }

  TriangleMesh mesh_;
  WindingNumber winding_;
  InsideGrid grid_;
  double volume_;
  Aabb bounds_;
  std::vector<double> cumulative_area_;
  std::vector<Eigen::Vector3d> normals_, vertex_normals_;
  std::vector<Eigen::Vector3d> face_centre_;  // a ball around each face: a quick distance bound
  std::vector<double> face_radius_;
  double max_face_radius_ = 0;
  std::unique_ptr<PointIndex> face_index_;  // over face_centre_
  std::vector<Crease> creases_;
};

}  // namespace

std::unique_ptr<Solid> make_mesh_solid(TriangleMesh mesh, double scale, const std::string& name) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw InputError(name + ": mesh scale must be positive and finite, got " +
                     std::to_string(scale));
  if (mesh.triangles.empty()) throw InputError(name + ": mesh has no triangles");
  orient_outward(mesh);
  validate_solid_mesh(mesh, name);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  for (Eigen::Vector3d& v : mesh.vertices) v = scale * (v - centre);
  return std::make_unique<MeshSolid>(std::move(mesh));
}

}  // namespace pba
