#include "geometry/winding_number.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_set>

namespace pba {
namespace {

constexpr int kLeafSize = 8;

std::uint64_t key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// Signed solid angle of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee 1983).
double solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

bool outside(const Aabb& box, const Eigen::Vector3d& p) {
  return (p.array() < box.min.array()).any() || (p.array() > box.max.array()).any();
}

}  // namespace

WindingNumber::WindingNumber(const TriangleMesh& mesh) : vertices_(mesh.vertices) {
  std::vector<int> order(mesh.triangles.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::vector<std::vector<Edge>> boundary;
  nodes_.reserve(2 * order.size() / kLeafSize + 2);
  if (!order.empty()) build(order, 0, static_cast<int>(order.size()), mesh, boundary);
  tri_.reserve(order.size());
  for (int t : order) tri_.push_back(mesh.triangles[t]);
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    Node& node = nodes_[n];
    const int count = node.end - node.begin;
    node.use_cap = static_cast<int>(boundary[n].size()) < count;
    if (!node.use_cap) continue;
    node.cap_begin = static_cast<int>(cap_.size());
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Edge& e : boundary[n]) {
      cap_.push_back(e);
      centre += vertices_[e.a];
    }
    node.cap_end = static_cast<int>(cap_.size());
    if (!boundary[n].empty()) node.cap_centre = centre / static_cast<double>(boundary[n].size());
  }
}

int WindingNumber::build(std::vector<int>& order, int begin, int end, const TriangleMesh& mesh,
                         std::vector<std::vector<Edge>>& boundary) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  boundary.emplace_back();
  Aabb box{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  Aabb centroids = box;
  for (int i = begin; i < end; ++i) {
    const Eigen::Vector3i& t = mesh.triangles[order[i]];
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      box.min = box.min.cwiseMin(mesh.vertices[t[k]]);
      box.max = box.max.cwiseMax(mesh.vertices[t[k]]);
      c += mesh.vertices[t[k]] / 3.0;
    }
    centroids.min = centroids.min.cwiseMin(c);
    centroids.max = centroids.max.cwiseMax(c);
  }
  nodes_[index].box = box;
  nodes_[index].begin = begin;
  nodes_[index].end = end;

  std::vector<Edge> edges;
  if (end - begin <= kLeafSize) {
    // Leaf: directed edges whose reverse is not in the leaf.
    std::unordered_set<std::uint64_t> present;
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3i& t = mesh.triangles[order[i]];
      for (int k = 0; k < 3; ++k) present.insert(key(t[k], t[(k + 1) % 3]));
    }
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3i& t = mesh.triangles[order[i]];
      for (int k = 0; k < 3; ++k)
        if (!present.count(key(t[(k + 1) % 3], t[k]))) edges.push_back({t[k], t[(k + 1) % 3]});
    }
  } else {
    // Median split along the longest axis of the centroid box.
    int axis = 0;
    (centroids.max - centroids.min).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    auto centroid = [&](int t) {
      const Eigen::Vector3i& f = mesh.triangles[t];
      return mesh.vertices[f[0]][axis] + mesh.vertices[f[1]][axis] + mesh.vertices[f[2]][axis];
    };
    // Ties broken by index so the tree does not depend on the std::nth_element implementation.
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int a, int b) {
                       const double ca = centroid(a), cb = centroid(b);
                       return ca < cb || (ca == cb && a < b);
                     });
    const int left = build(order, begin, mid, mesh, boundary);
    const int right = build(order, mid, end, mesh, boundary);
    nodes_[index].left = left;
    nodes_[index].right = right;
    // Boundary of the union: child boundary edges not cancelled by the other child.
    for (int pass = 0; pass < 2; ++pass) {
      const std::vector<Edge>& mine = boundary[pass == 0 ? left : right];
      const std::vector<Edge>& other = boundary[pass == 0 ? right : left];
      std::unordered_set<std::uint64_t> present;
      for (const Edge& e : other) present.insert(key(e.a, e.b));
      for (const Edge& e : mine)
        if (!present.count(key(e.b, e.a))) edges.push_back(e);
    }
  }
  boundary[index] = std::move(edges);
  return index;
}

double WindingNumber::operator()(const Eigen::Vector3d& p) const {
  if (nodes_.empty()) return 0.0;
  double total = 0.0;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.use_cap && outside(node.box, p)) {
      // The patch winds around p as much as the fan of its boundary around cap_centre.
      const Eigen::Vector3d c = node.cap_centre - p;
      for (int i = node.cap_begin; i < node.cap_end; ++i)
        total += solid_angle(vertices_[cap_[i].a] - p, vertices_[cap_[i].b] - p, c);
    } else if (node.left < 0) {
      for (int i = node.begin; i < node.end; ++i)
        total += solid_angle(vertices_[tri_[i][0]] - p, vertices_[tri_[i][1]] - p,
                             vertices_[tri_[i][2]] - p);
    } else {
      stack[top++] = node.right;
      stack[top++] = node.left;
    }
  }
  return total / (4.0 * std::numbers::pi);
}

}  // namespace pba
