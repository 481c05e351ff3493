// Loads a triangle mesh from .obj (tinyobjloader; polygons are triangulated) or .ply (ASCII or
// binary little-endian; vertex x y z [red green blue], face vertex_indices lists; see
// ply_reader.h). Colours, when every vertex has one, are returned in [0, 1].
// Every failure is an InputError whose message starts with the path (and line, if known):
// missing or unreadable file, parse error, no triangles, non-finite coordinate, index out of
// range, unsupported extension, a limit below exceeded (docs/job-format.md lists them). The mesh
// is not checked for closedness (mesh_check.h).
#pragma once

#include <cstddef>
#include <string>

#include "geometry/triangle_mesh.h"

namespace pba {

// Limits that keep a hostile file from taking minutes or gigabytes before it is refused.
constexpr int kMaxPolygonVertices = 1024;          // per OBJ face (triangulation is quadratic)
constexpr std::size_t kMaxObjLineBytes = 1 << 20;  // per OBJ line

TriangleMesh load_mesh(const std::string& path);

}  // namespace pba
