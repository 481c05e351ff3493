#include "geometry/mesh_loader.h"

#include <gtest/gtest.h>

#include "geometry/mesh_check.h"
#include "geometry_test_util.h"
#include "tests/test_paths.h"

namespace pba {
namespace {

using test::expect_input_error;
using test::geometry_data;

TEST(MeshLoader, ReadsObjCube) {
  const TriangleMesh m = load_mesh(geometry_data("cube.obj"));
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(m.colors.empty());
  EXPECT_EQ(m.vertices[6], Eigen::Vector3d(0.5, 0.5, 0.5));
}

TEST(MeshLoader, TriangulatesObjQuads) {
  const TriangleMesh m = load_mesh(geometry_data("cube_quads.obj"));
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NO_THROW(validate_solid_mesh(m, "cube_quads.obj"));
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-12);
}

TEST(MeshLoader, ReadsAsciiPlyWithColours) {
  const TriangleMesh m = load_mesh(geometry_data("cube_ascii.ply"));
  ASSERT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);  // 6 quads, fanned
  ASSERT_EQ(m.colors.size(), 8u);
  EXPECT_EQ(m.colors[0], Eigen::Vector3f(1.0f, 0.0f, 0.0f));
  EXPECT_EQ(m.colors[7], Eigen::Vector3f(0.0f, 0.0f, 0.0f));
  EXPECT_NO_THROW(validate_solid_mesh(m, "cube_ascii.ply"));
}

TEST(MeshLoader, ReadsBinaryLittleEndianPly) {
  const TriangleMesh m = load_mesh(geometry_data("cube_binary.ply"));
  ASSERT_EQ(m.vertices.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(m.colors.empty());
  EXPECT_EQ(m.vertices[1], Eigen::Vector3d(0.5, -0.5, -0.5));
  EXPECT_EQ(m.triangles[11], Eigen::Vector3i(0, 7, 3));
  EXPECT_NEAR(signed_volume(m), 1.0, 1e-12);
}

TEST(MeshLoader, MissingFile) {
  expect_input_error([] { load_mesh(geometry_data("does_not_exist.obj")); },
                     {"does_not_exist.obj", "does not exist"});
}

TEST(MeshLoader, UnsupportedExtension) {
  expect_input_error([] { load_mesh(geometry_data("cube.stl")); },
                     {"cube.stl", "unsupported", ".stl"});
}

TEST(MeshLoader, ObjIndexOutOfRange) {
  expect_input_error([] { load_mesh(geometry_data("cube_bad_index.obj")); },
                     {"cube_bad_index.obj:21:", "index 9", "out of range"});
}

TEST(MeshLoader, ObjNaN) {
  expect_input_error([] { load_mesh(geometry_data("cube_nan.obj")); },
                     {"cube_nan.obj:7:", "is not a number"});
}

TEST(MeshLoader, ObjGarbageNumber) {
  expect_input_error([] { load_mesh(geometry_data("cube_garbage.obj")); },
                     {"cube_garbage.obj:4:", "'abc' is not a number"});
}

TEST(MeshLoader, NoTriangles) {
  expect_input_error([] { load_mesh(geometry_data("no_triangles.obj")); },
                     {"no_triangles.obj", "no triangles"});
}

TEST(MeshLoader, PlyIndexOutOfRange) {
  expect_input_error([] { load_mesh(geometry_data("cube_bad_index.ply")); },
                     {"cube_bad_index.ply", "index 7", "out of range"});
}

TEST(MeshLoader, PlyGarbageNumberHasLine) {
  expect_input_error([] { load_mesh(geometry_data("cube_garbage.ply")); },
                     {"cube_garbage.ply:11:", "'zz' is not a number"});
}

TEST(MeshLoader, PlyListLongerThanTheFile) {
  // Found by fuzz_ply: an ASCII list length of 1e300 (an unknown element, so not a face) was
  // converted to the loop's long counter: undefined behaviour.
  const std::string path =
      std::string(PBA_SOURCE_DIR) + "/tests/fuzz/corpus/ply/regress_list_length_1e300.ply";
  expect_input_error([&] { load_mesh(path); }, {"regress_list_length_1e300.ply",
                                                "list length 1e+300", "longer than the file"});
}

TEST(MeshLoader, PlyTruncated) {
  expect_input_error([] { load_mesh(geometry_data("cube_truncated.ply")); },
                     {"cube_truncated.ply", "unexpected end of file"});
}

TEST(MeshLoader, PlyBigEndianUnsupported) {
  expect_input_error([] { load_mesh(geometry_data("cube_big_endian.ply")); },
                     {"cube_big_endian.ply:2:", "binary_big_endian"});
}

TEST(MeshLoader, OpenMeshLoadsButFailsValidation) {
  const std::string path = geometry_data("cube_open.obj");
  const TriangleMesh m = load_mesh(path);
  expect_input_error([&] { validate_solid_mesh(m, path); },
                     {"cube_open.obj", "not closed", "3 boundary edge", "(-0.5, -0.5, -0.5)"});
}

}  // namespace
}  // namespace pba
