// Generalized winding number w(p) of a closed, consistently oriented triangle mesh (Jacobson,
// Kavan, Sorkine-Hornung 2013, "Robust inside-outside segmentation using generalized winding
// numbers"): w(p) = sum over triangles of their signed solid angle at p / 4 pi; about 1
// inside, 0 outside, robust for points near the surface.
//
// Hierarchical evaluation (their section 3.2): a BVH over the triangles stores, per node, the
// boundary edges of its patch. For p outside a node's box, the patch can be replaced by a fan
// of those edges around their centroid (patch and reversed fan form a closed surface that
// does not wind around p), which is exact, not an approximation, and much cheaper for big
// nodes. For a closed mesh the root has no boundary, so points outside its box cost nothing.
//
// Input: mesh with #V vertices, #F triangles (validated by validate_solid_mesh). Queries are
// const and thread-safe.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/solid.h"
#include "geometry/triangle_mesh.h"

namespace pba {

class WindingNumber {
 public:
  explicit WindingNumber(const TriangleMesh& mesh);
  double operator()(const Eigen::Vector3d& p) const;

 private:
  struct Node {
    Aabb box;
    int left = -1, right = -1;       // children; -1 for a leaf
    int begin = 0, end = 0;          // range in tri_ (leaves)
    int cap_begin = 0, cap_end = 0;  // range in cap_ (boundary edges of the patch)
    Eigen::Vector3d cap_centre = Eigen::Vector3d::Zero();
    bool use_cap = false;  // cheaper than descending when p is outside the box
  };
  struct Edge {
    int a, b;
  };
  int build(std::vector<int>& order, int begin, int end, const TriangleMesh& mesh,
            std::vector<std::vector<Edge>>& boundary);

  std::vector<Node> nodes_;
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Eigen::Vector3i> tri_;  // triangles in BVH leaf order
  std::vector<Edge> cap_;
};

}  // namespace pba
