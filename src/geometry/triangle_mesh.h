// A triangle mesh as loaded from disk: #V positions, #F triangles (indices into vertices,
// counter-clockwise seen from outside once oriented), optional #V per-vertex RGB colours in
// [0, 1] (empty when the file has none).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace pba {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3f> colors;  // per vertex, empty if none
};

}  // namespace pba
