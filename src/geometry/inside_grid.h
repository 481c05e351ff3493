// A cell grid that answers most inside/outside queries of a closed mesh in O(1).
// Over the mesh's bounding box, cells whose (closed) box overlaps a triangle's bounding box,
// padded by 1e-9 of the mesh diagonal, are marked `kSurface`; the remaining cells form
// face-connected components that no triangle touches, so each lies entirely inside or
// outside: one winding-number evaluation at a cell centre of each component (the first in
// scan order) classifies it. Queries in surface cells must be answered exactly by the caller.
//
// Input: a validated mesh (#V, #F) and its winding number. The longest axis gets
// clamp(2 sqrt(#F), 16, 128) cells. Queries are const and thread-safe.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "geometry/winding_number.h"

namespace pba {

class InsideGrid {
 public:
  enum State : std::uint8_t { kOutside = 0, kInside = 1, kSurface = 2 };
  InsideGrid(const TriangleMesh& mesh, const WindingNumber& winding);
  // State of the cell containing p; kOutside for p outside the grid.
  State classify(const Eigen::Vector3d& p) const;
  // Fraction of cells marked kSurface (for diagnostics).
  double surface_fraction() const;

 private:
  std::int64_t index(int i, int j, int k) const {
    return (static_cast<std::int64_t>(k) * dims_.y() + j) * dims_.x() + i;
  }
  Eigen::Vector3d origin_;
  double cell_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<State> cells_;
};

}  // namespace pba
