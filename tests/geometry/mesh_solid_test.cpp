#include <gtest/gtest.h>

#include "geometry/mesh_check.h"
#include "geometry/mesh_loader.h"
#include "geometry/solid.h"
#include "geometry_test_util.h"

namespace pba {
namespace {

TEST(GeomMeshSolid, RecentresScalesAndKeepsVolume) {
  TriangleMesh cube = load_mesh(test::geometry_data("cube.obj"));
  for (Eigen::Vector3d& v : cube.vertices) v += Eigen::Vector3d(5.0, 6.0, 7.0);
  const auto solid = make_mesh_solid(cube, 2.0, "cube.obj");
  EXPECT_NEAR(solid->volume(), 8.0, 1e-12);
  EXPECT_TRUE(solid->bounds().min.isApprox(Eigen::Vector3d::Constant(-1.0)));
  EXPECT_TRUE(solid->bounds().max.isApprox(Eigen::Vector3d::Constant(1.0)));
  EXPECT_TRUE(solid->contains({0.9, -0.9, 0.9}));
  EXPECT_FALSE(solid->contains({1.1, 0.0, 0.0}));
}

TEST(GeomMeshSolid, FlipsInvertedMesh) {
  const auto solid = make_mesh_solid(load_mesh(test::geometry_data("cube_inverted.obj")), 1.0);
  EXPECT_NEAR(solid->volume(), 1.0, 1e-12);
  EXPECT_TRUE(solid->contains({0.0, 0.0, 0.0}));
}

TEST(GeomMeshSolid, RejectsOpenMeshAndBadScale) {
  test::expect_input_error(
      [] { make_mesh_solid(load_mesh(test::geometry_data("cube_open.obj")), 1.0, "open.obj"); },
      {"open.obj", "not closed"});
  test::expect_input_error(
      [] { make_mesh_solid(load_mesh(test::geometry_data("cube.obj")), 0.0, "cube.obj"); },
      {"cube.obj", "scale"});
}

// An octahedron of unit radius whose top vertex is pushed down to y = −0.3: a convex bottom
// half and a dent on top.
TriangleMesh dented_octahedron() {
  TriangleMesh m;
  m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, -0.3, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int sx : {1, -1})
    for (int sy : {1, -1})
      for (int sz : {1, -1}) {
        const int x = sx > 0 ? 0 : 1, y = sy > 0 ? 2 : 3, z = sz > 0 ? 4 : 5;
        if (sx * sy * sz > 0)
          m.triangles.emplace_back(x, y, z);
        else
          m.triangles.emplace_back(x, z, y);
      }
  return m;
}

// The faces a splat may not reach past (clip lines from the mesh's own faces): on a convex
// patch its faces, at a dent none (its faces' planes cut through the surface around it).
TEST(GeomMeshSolid, SupportingFacesAreAConvexPatchsFaces) {
  const auto cube = make_mesh_solid(load_mesh(test::geometry_data("cube.obj")), 2.0, "cube.obj");
  const auto corner = cube->supporting_faces({0.95, 0.95, 0.95}, 0.2);
  Eigen::Vector3d seen = Eigen::Vector3d::Zero();
  for (const ClipPlane& p : corner) {
    EXPECT_NEAR(p.m.maxCoeff(), 1.0, 1e-12);  // an axis, the face at +1
    EXPECT_NEAR(p.h, 1.0, 1e-12);
    seen += p.m;
  }
  EXPECT_TRUE((seen.array() > 0.5).all());                      // all three faces
  EXPECT_TRUE(cube->supporting_faces({0, 0, 0}, 0.5).empty());  // no face within reach
  // Recentred on its box: the dent's vertex at y = 0.2, a bottom face's centre at y = 1/6.
  const auto dented = make_mesh_solid(dented_octahedron(), 1.0, "dented");
  EXPECT_TRUE(dented->supporting_faces({0, 0.2, 0}, 0.3).empty());
  const auto bottom = dented->supporting_faces({1.0 / 3, 1.0 / 6, 1.0 / 3}, 0.1);
  ASSERT_EQ(bottom.size(), 1u);
  EXPECT_TRUE(bottom[0].m.isApprox(Eigen::Vector3d(1, -1, 1).normalized()));
}

// A mesh's convex creases clip like a box's edges: a flat-shaded sample near one gets the
// other face's plane; the face diagonals (coplanar triangles) and smooth samples get none.
TEST(GeomMeshSolid, ConvexCreasesAreSharpEdges) {
  const auto cube = make_mesh_solid(load_mesh(test::geometry_data("cube.obj")), 2.0, "cube.obj");
  const Eigen::Vector3d up(0, 1, 0);
  EXPECT_TRUE(cube->sharp_edges({0.0, 1.0, 0.0}, up, 0.1).empty());  // mid-face, on a diagonal
  const auto edge = cube->sharp_edges({0.95, 1.0, 0.3}, up, 0.1);    // near the x = 1 face
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_TRUE(edge[0].m.isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_NEAR(edge[0].h, 1.0, 1e-12);
  const auto corner = cube->sharp_edges({-0.97, 1.0, -0.9}, up, 0.2);  // x = -1 nearest, z = -1
  ASSERT_EQ(corner.size(), 2u);
  EXPECT_TRUE(corner[0].m.isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_TRUE(corner[1].m.isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_TRUE(cube->sharp_edges({0.85, 1.0, 0.0}, up, 0.1).empty());  // beyond reach
  const Eigen::Vector3d smooth = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_TRUE(cube->sharp_edges({0.95, 1.0, 0.0}, smooth, 0.1).empty());
}

TEST(GeomMeshSolid, BunnyVolumeAndBounds) {
  const auto bunny = make_mesh_solid(load_mesh(test::bunny_path()), 1.0, "bunny.obj");
  const Eigen::Vector3d extent = bunny->bounds().max - bunny->bounds().min;
  EXPECT_NEAR(extent.maxCoeff(), 1.0, 1e-6);
  EXPECT_NEAR((bunny->bounds().max + bunny->bounds().min).norm(), 0.0, 1e-6);
  EXPECT_NEAR(bunny->volume(), 0.199792, 1e-6);
}

}  // namespace
}  // namespace pba
