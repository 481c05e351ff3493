// A small PLY reader: ASCII and binary little-endian. Reads the `vertex` element's x, y, z
// and optional red, green, blue (integer types scaled by 1/255, float types taken as is) and
// the `face` element's vertex_indices (or vertex_index) lists, fan-triangulating polygons.
// Other elements and properties are skipped. Throws InputError naming `path` (and the line,
// for ASCII files and the header).
#pragma once

#include <string>

#include "geometry/triangle_mesh.h"

namespace pba {

// Records per element: a header may declare any count, the body is read record by record.
constexpr long kMaxPlyElementCount = 100'000'000;

TriangleMesh read_ply(const std::string& path);

}  // namespace pba
