#include "geometry/mesh_loader.h"

#include "geometry/mesh_check.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "geometry/ply_reader.h"
#include "util/error.h"

namespace pba {
namespace {

// tinyobjloader reads "nan" or "abc" as 0 and accepts out-of-range indices silently, so a
// first pass over the `v` and `f` lines checks numbers and indices and reports the line.
void prescan_obj(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int line_number = 0;
  long vertex_count = 0;
  std::vector<std::pair<int, long>> forward_refs;  // (line, index) beyond the vertices so far
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream tokens(line);
    std::string keyword;
    if (!(tokens >> keyword)) continue;
    if (keyword == "v") {
      for (int k = 0; k < 3; ++k) {
        std::string token;
        if (!(tokens >> token))
          throw InputError(FileLoc{path, line_number, 1}, "vertex has fewer than 3 coordinates");
        char* end = nullptr;
        const double value = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0')
          throw InputError(FileLoc{path, line_number, 1},
                           "vertex coordinate '" + token + "' is not a number");
        if (!std::isfinite(value))
          throw InputError(FileLoc{path, line_number, 1},
                           "vertex coordinate '" + token + "' is not finite");
      }
      ++vertex_count;
    } else if (keyword == "f") {
      std::string token;
      while (tokens >> token) {
        char* end = nullptr;
        const long index = std::strtol(token.c_str(), &end, 10);
        if (end == token.c_str() || (*end != '\0' && *end != '/'))
          throw InputError(FileLoc{path, line_number, 1},
                           "face index '" + token + "' is not an integer");
        const long resolved = index < 0 ? vertex_count + index + 1 : index;  // 1-based
        if (index == 0 || resolved < 1)
          throw InputError(FileLoc{path, line_number, 1},
                           "face vertex index " + std::to_string(index) + " is out of range");
        if (resolved > vertex_count) forward_refs.emplace_back(line_number, index);
      }
    }
  }
  for (const auto& [where, index] : forward_refs)
    if (index > vertex_count)
      throw InputError(FileLoc{path, where, 1}, "face vertex index " + std::to_string(index) +
                                                    " is out of range (the file has " +
                                                    std::to_string(vertex_count) + " vertices)");
}

TriangleMesh read_obj(const std::string& path) {
  prescan_obj(path);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  const std::string base = std::filesystem::path(path).parent_path().string();
  // No fallback colours: colours are kept only when every vertex has one.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(),
                        base.empty() ? nullptr : base.c_str(), /*triangulate=*/true,
                        /*default_vcols_fallback=*/false)) {
    throw InputError(path + ": cannot parse OBJ: " + err);
  }
  TriangleMesh mesh;
  const std::size_t nv = attrib.vertices.size() / 3;
  mesh.vertices.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i)
    mesh.vertices.emplace_back(attrib.vertices[3 * i], attrib.vertices[3 * i + 1],
                               attrib.vertices[3 * i + 2]);
  if (attrib.colors.size() == 3 * nv && nv > 0) {
    for (std::size_t i = 0; i < nv; ++i)
      mesh.colors.emplace_back(static_cast<float>(attrib.colors[3 * i]),
                               static_cast<float>(attrib.colors[3 * i + 1]),
                               static_cast<float>(attrib.colors[3 * i + 2]));
  }
  for (const tinyobj::shape_t& shape : shapes) {
    std::size_t offset = 0;
    for (const auto count : shape.mesh.num_face_vertices) {
      // Polygons that tinyobjloader could not triangulate are fanned here.
      for (std::size_t k = 1; k + 1 < count; ++k)
        mesh.triangles.emplace_back(shape.mesh.indices[offset].vertex_index,
                                    shape.mesh.indices[offset + k].vertex_index,
                                    shape.mesh.indices[offset + k + 1].vertex_index);
      offset += count;
    }
  }
  return mesh;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".ply")
    throw InputError(path + ": unsupported mesh file extension '" + ext +
                     "' (expected .obj or .ply)");
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": mesh file does not exist");
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": mesh path is not a regular file");
  if (!std::ifstream(path, std::ios::binary))
    throw InputError(path + ": cannot open mesh file for reading");

  TriangleMesh mesh = ext == ".obj" ? read_obj(path) : read_ply(path);

  check_mesh_data(mesh, path);
  return mesh;
}

}  // namespace pba
