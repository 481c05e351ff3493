#include "geometry/mesh_check.h"

#include <gtest/gtest.h>

#include "geometry/mesh_loader.h"
#include "geometry_test_util.h"

namespace pba {
namespace {

using test::expect_input_error;
using test::geometry_data;

TEST(MeshCheck, CubePassesWithUnitVolume) {
  const TriangleMesh m = load_mesh(geometry_data("cube.obj"));
  EXPECT_NO_THROW(validate_solid_mesh(m, "cube.obj"));
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-14);
}

TEST(MeshCheck, VolumeIsTranslationInvariant) {
  TriangleMesh m = load_mesh(geometry_data("cube.obj"));
  for (Eigen::Vector3d& v : m.vertices) v = 2.0 * v + Eigen::Vector3d(3.0, -7.0, 11.0);
  EXPECT_NEAR(signed_volume(m), 8.0, 1e-12);
}

TEST(MeshCheck, BunnyIsClosedAndOutward) {
  const TriangleMesh m = load_mesh(test::bunny_path());
  EXPECT_EQ(m.vertices.size(), 1839u);
  EXPECT_EQ(m.triangles.size(), 3674u);
  EXPECT_NO_THROW(validate_solid_mesh(m, "bunny.obj"));
  EXPECT_GT(signed_volume(m), 0.15);
}

TEST(MeshCheck, InvertedMeshIsReportedThenFlipped) {
  TriangleMesh m = load_mesh(geometry_data("cube_inverted.obj"));
  EXPECT_NEAR(signed_volume(m), -1.0, 1e-14);
  expect_input_error([&] { validate_solid_mesh(m, "cube_inverted.obj"); },
                     {"cube_inverted.obj", "signed volume"});
  orient_outward(m);
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-14);
  EXPECT_NO_THROW(validate_solid_mesh(m, "cube_inverted.obj"));
}

TEST(MeshCheck, InconsistentOrientation) {
  const TriangleMesh m = load_mesh(geometry_data("cube_misoriented.obj"));
  expect_input_error([&] { validate_solid_mesh(m, "cube_misoriented.obj"); },
                     {"cube_misoriented.obj", "not consistently oriented", "3 edge"});
}

TEST(MeshCheck, NonManifoldEdge) {
  const TriangleMesh m = load_mesh(geometry_data("cube_nonmanifold.obj"));
  expect_input_error([&] { validate_solid_mesh(m, "fin.obj"); },
                     {"fin.obj", "0 boundary edge", "1 non-manifold edge", "(0.5, -0.5, -0.5)"});
}

TEST(MeshCheck, DegenerateTriangle) {
  TriangleMesh m = load_mesh(geometry_data("cube.obj"));
  // Split triangle 0 (0, 3, 2) at the midpoint of its edge 3-2 with a zero-area sliver kept.
  m.vertices.emplace_back(0.0, 0.5, -0.5);
  const int mid = 8;
  m.triangles[0] = Eigen::Vector3i(0, 3, mid);
  m.triangles.emplace_back(0, mid, 2);
  m.triangles.emplace_back(3, 2, mid);  // collinear: zero area
  expect_input_error([&] { validate_solid_mesh(m, "sliver.obj"); },
                     {"sliver.obj", "1 degenerate", "triangle 13"});
}

TEST(MeshCheck, EmptyAndOutOfRange) {
  TriangleMesh m;
  expect_input_error([&] { validate_solid_mesh(m, "empty.obj"); }, {"empty.obj", "no triangles"});
  m = load_mesh(geometry_data("cube.obj"));
  m.triangles[3][1] = 42;
  expect_input_error([&] { validate_solid_mesh(m, "x.obj"); }, {"x.obj", "42", "out of range"});
}

}  // namespace
}  // namespace pba
