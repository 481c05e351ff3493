#include "geometry/mesh_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

#include "util/error.h"
#include "util/text.h"

namespace pba {
namespace {

std::string format_point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// Degenerate triangles, relative to the mesh size.
void check_degenerate_triangles(const TriangleMesh& mesh, const std::string& path) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double diag2 = (hi - lo).squaredNorm();
  int degenerate = 0, first_degenerate = -1;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    const double area = 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                                  .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                                  .norm();
    if (area <= 1e-12 * diag2 || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      if (degenerate++ == 0) first_degenerate = static_cast<int>(f);
    }
  }
  if (degenerate == 0) return;
  const Eigen::Vector3i& t = mesh.triangles[first_degenerate];
  throw InputError(path + ": " + std::to_string(degenerate) +
                   " degenerate (zero-area) triangle(s); the first is triangle " +
                   std::to_string(first_degenerate) + " with vertices " +
                   format_point(mesh.vertices[t[0]]) + " " + format_point(mesh.vertices[t[1]]) +
                   " " + format_point(mesh.vertices[t[2]]));
}

// Per undirected edge {lo, hi}: how often it is traversed lo->hi and hi->lo. A closed,
// consistently oriented mesh has exactly one of each.
struct EdgeUse {
  int forward = 0, backward = 0;
  bool visited = false;
};

std::unordered_map<std::uint64_t, EdgeUse> edge_uses(const TriangleMesh& mesh) {
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      EdgeUse& use = edges[edge_key(std::min(a, b), std::max(a, b))];
      ++(a < b ? use.forward : use.backward);
    }
  return edges;
}

// Every edge used by exactly two triangles, once in each direction.
void check_closed_and_oriented(const TriangleMesh& mesh, const std::string& path) {
  std::unordered_map<std::uint64_t, EdgeUse> edges = edge_uses(mesh);
  // Visit edges in triangle order so the reported first offender is deterministic.
  int boundary = 0, non_manifold = 0, misoriented = 0;
  int first_a = -1, first_b = -1, first_kind = -1;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      EdgeUse& use = edges[edge_key(std::min(a, b), std::max(a, b))];
      if (use.visited) continue;
      use.visited = true;
      const int count = use.forward + use.backward;
      int kind = -1;
      if (count == 1) {
        kind = 0, ++boundary;
      } else if (count > 2) {
        kind = 1, ++non_manifold;
      } else if (use.forward != 1) {
        kind = 2, ++misoriented;
      }
      // Closedness errors take precedence over orientation in the report.
      if (kind >= 0 && (first_kind < 0 || (first_kind == 2 && kind < 2)))
        first_a = a, first_b = b, first_kind = kind;
    }
  if (boundary > 0 || non_manifold > 0) {
    static const char* kKinds[] = {"boundary", "non-manifold", "inconsistently oriented"};
    throw InputError(path + ": mesh is not closed: " + std::to_string(boundary) +
                     " boundary edge(s) (used by one triangle) and " +
                     std::to_string(non_manifold) +
                     " non-manifold edge(s) (used by more than two); the first is a " +
                     kKinds[first_kind] + " edge from vertex " + std::to_string(first_a) + " " +
                     format_point(mesh.vertices[first_a]) + " to vertex " +
                     std::to_string(first_b) + " " + format_point(mesh.vertices[first_b]));
  }
  if (misoriented > 0)
    throw InputError(path + ": mesh is not consistently oriented: " + std::to_string(misoriented) +
                     " edge(s) are traversed in the same direction by both of their triangles; "
                     "the first is the edge from vertex " +
                     std::to_string(first_a) + " " + format_point(mesh.vertices[first_a]) +
                     " to vertex " + std::to_string(first_b) + " " +
                     format_point(mesh.vertices[first_b]));
}

}  // namespace

double signed_volume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return volume / 6.0;
}

void orient_outward(TriangleMesh& mesh) {
  if (signed_volume(mesh) >= 0.0) return;
  for (Eigen::Vector3i& t : mesh.triangles) std::swap(t[1], t[2]);
}

void check_mesh_data(const TriangleMesh& mesh, const std::string& path) {
  if (mesh.triangles.empty()) throw InputError(path + ": mesh has no triangles");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = mesh.vertices[i][c];
      if (!std::isfinite(x))
        throw InputError(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
      if (!(std::abs(x) <= kMaxMeshCoordinate))
        throw InputError(path + ": vertex " + std::to_string(i) + " has coordinate " +
                         format_limit(x) + ", out of range (at most " +
                         format_limit(kMaxMeshCoordinate) + " in magnitude)");
    }
  const int nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[f][k] < 0 || mesh.triangles[f][k] >= nv)
        throw InputError(path + ": triangle " + std::to_string(f) + " has vertex index " +
                         std::to_string(mesh.triangles[f][k]) + " out of range [0, " +
                         std::to_string(nv) + ")");
}

void validate_solid_mesh(const TriangleMesh& mesh, const std::string& path) {
  check_mesh_data(mesh, path);
  check_degenerate_triangles(mesh, path);
  check_closed_and_oriented(mesh, path);
  const double volume = signed_volume(mesh);
  if (!(volume > 0.0))
    throw InputError(path + ": mesh has non-positive signed volume " + std::to_string(volume) +
                     " (inside out; orient_outward flips it)");
}

}  // namespace pba
