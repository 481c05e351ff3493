#include "geometry/mesh_loader.h"

#include "geometry/mesh_check.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "geometry/ply_reader.h"
#include "util/error.h"
#include "util/text.h"

namespace pba {
namespace {

// One line as tinyobjloader splits them: at "\n", "\r\n" or a lone "\r". A NUL byte (which
// tinyobjloader takes for the end of a line, hiding what follows) or a line longer than
// kMaxObjLineBytes is an error.
bool next_obj_line(std::istream& in, std::string& line, const std::string& path, int number) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  for (;;) {
    const int c = sb->sbumpc();
    if (c == '\n') return true;
    if (c == '\r') {
      if (sb->sgetc() == '\n') sb->sbumpc();
      return true;
    }
    if (c == std::char_traits<char>::eof()) return !line.empty();
    if (c == '\0')
      throw InputError(FileLoc{path, number, static_cast<int>(line.size()) + 1},
                       "NUL byte in an OBJ file (not a text file?)");
    if (line.size() >= kMaxObjLineBytes)
      throw InputError(FileLoc{path, number, 1}, "line is longer than " +
                                                     std::to_string(kMaxObjLineBytes) +
                                                     " bytes, the limit for OBJ lines");
    line += static_cast<char>(c);
  }
}

// A decimal number as tinyobjloader reads it: no hex floats, no inf or nan (which it reads as 0).
bool is_decimal_number(const std::string& token) {
  if (token.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  char* end = nullptr;
  std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

// tinyobjloader reads "nan" or "abc" as 0, turns 1e39 into inf (floats) and accepts
// out-of-range indices silently, so a first pass over the `v` and `f` lines checks numbers,
// polygon sizes and indices and reports the line.
void prescan_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int line_number = 0;
  long vertex_count = 0;
  std::vector<std::pair<int, long>> forward_refs;  // (line, index) beyond the vertices so far
  while (next_obj_line(in, line, path, line_number + 1)) {
    ++line_number;
    std::istringstream tokens(line);
    std::string keyword;
    if (!(tokens >> keyword)) continue;
    const FileLoc loc{path, line_number, 1};
    if (keyword == "v") {
      for (int k = 0; k < 3; ++k) {
        std::string token;
        if (!(tokens >> token)) throw InputError(loc, "vertex has fewer than 3 coordinates");
        if (!is_decimal_number(token))
          throw InputError(loc, "vertex coordinate '" + shorten(token) +
                                    "' is not a number (decimal digits only: tinyobjloader "
                                    "reads hex floats, inf and nan as 0)");
        const double value = std::strtod(token.c_str(), nullptr);
        if (!(std::abs(value) <= kMaxMeshCoordinate))
          throw InputError(loc, "vertex coordinate " + shorten(token) +
                                    " is out of range (at most " +
                                    format_limit(kMaxMeshCoordinate) + " in magnitude)");
      }
      ++vertex_count;
    } else if (keyword == "f") {
      std::string token;
      int corners = 0;
      while (tokens >> token) {
        if (++corners > kMaxPolygonVertices)
          throw InputError(loc, "polygon has more than " + std::to_string(kMaxPolygonVertices) +
                                    " vertices, the limit for one OBJ face");
        char* end = nullptr;
        errno = 0;
        const long index = std::strtol(token.c_str(), &end, 10);
        if (end == token.c_str() || (*end != '\0' && *end != '/'))
          throw InputError(loc, "face index '" + shorten(token) + "' is not an integer");
        const long resolved = index < 0 ? vertex_count + index + 1 : index;  // 1-based
        if (errno == ERANGE || index == 0 || resolved < 1 || index > INT_MAX)
          throw InputError(loc, "face vertex index " +
                                    shorten(token.substr(0, end - token.c_str())) +
                                    " is out of range");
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
