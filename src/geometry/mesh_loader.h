// Loads a triangle mesh from .obj (tinyobjloader; polygons are triangulated) or .ply (ASCII or
// binary little-endian; vertex x y z [red green blue], face vertex_indices lists; see
// ply_reader.h). Colours, when every vertex has one, are returned in [0, 1].
// Every failure is an InputError whose message starts with the path (and line, if known):
// missing or unreadable file, parse error, no triangles, non-finite coordinate, index out of
// range, unsupported extension. The mesh is not checked for closedness (mesh_check.h).
#pragma once

#include <string>

#include "geometry/triangle_mesh.h"

namespace pba {

TriangleMesh load_mesh(const std::string& path);

}  // namespace pba
