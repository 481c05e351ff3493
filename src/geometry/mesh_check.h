// Checks that a triangle mesh bounds a solid, so inside and outside are well defined.
//   validate_solid_mesh: throws InputError (naming `path_for_messages`) unless
//     - every index is in range and every coordinate finite,
//     - no triangle is degenerate (area <= 1e-12 * bounding-box diagonal^2),
//     - the mesh is closed: every edge is shared by exactly two triangles (reports the number
//       of boundary and non-manifold edges and the first offending edge's vertex positions),
//     - it is consistently oriented (the two triangles of an edge traverse it in opposite
//       directions),
//     - its signed volume is positive (an inverted mesh: call orient_outward first).
//   signed_volume: sum over triangles of det(a, b, c) / 6 (divergence theorem).
//   orient_outward: flips every triangle when the signed volume is negative.
#pragma once

#include <string>

#include "geometry/triangle_mesh.h"

namespace pba {

// Vertex coordinates (before the job's scale) may not exceed this magnitude: volumes and areas
// of larger meshes overflow, and OBJ coordinates are read as floats.
constexpr double kMaxMeshCoordinate = 1e9;

// Throws InputError unless the mesh has triangles, coordinates within kMaxMeshCoordinate and
// indices in range.
void check_mesh_data(const TriangleMesh& mesh, const std::string& path_for_messages);
void validate_solid_mesh(const TriangleMesh& mesh, const std::string& path_for_messages);
double signed_volume(const TriangleMesh& mesh);
void orient_outward(TriangleMesh& mesh);

}  // namespace pba
