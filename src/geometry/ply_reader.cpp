#include "geometry/ply_reader.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "geometry/mesh_check.h"
#include "util/error.h"
#include "util/text.h"

namespace pba {
namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

int type_size(Type t) {
  static constexpr int kSizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return kSizes[static_cast<int>(t)];
}
bool is_integer(Type t) {
  return t != Type::kFloat32 && t != Type::kFloat64;
}

bool parse_type(const std::string& name, Type* type) {
  static const std::pair<const char*, Type> kNames[] = {
      {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
      {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
      {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
      {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& [n, t] : kNames)
    if (name == n) {
      *type = t;
      return true;
    }
  return false;
}

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  long count = 0;
  std::vector<Property> properties;
};

// Reads values from the body: ASCII tokens or little-endian binary words.
class BodyReader {
 public:
  BodyReader(const std::string& path, const std::string& data, std::size_t pos, bool ascii,
             int line)
      : path_(path), data_(data), pos_(pos), ascii_(ascii), line_(line) {}

  double read(Type type, const char* what) {
    return ascii_ ? read_ascii(what) : read_binary(type, what);
  }

 private:
  double read_ascii(const char* what) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size())
      throw InputError(FileLoc{path_, line_, 1},
                       std::string("unexpected end of file reading ") + what);
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    const std::string token = data_.substr(start, pos_ - start);
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0')
      throw InputError(FileLoc{path_, line_, 1},
                       "'" + token + "' is not a number (reading " + what + ")");
    return value;
  }

  template <typename T>
  T load() {
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
      unsigned char bytes[sizeof(T)];
      std::memcpy(bytes, &value, sizeof(T));
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
      std::memcpy(&value, bytes, sizeof(T));
    }
    pos_ += sizeof(T);
    return value;
  }

  double read_binary(Type type, const char* what) {
    if (pos_ + type_size(type) > data_.size())
      throw InputError(path_ + ": unexpected end of file reading " + what);
    switch (type) {
      case Type::kInt8:
        return load<std::int8_t>();
      case Type::kUint8:
        return load<std::uint8_t>();
      case Type::kInt16:
        return load<std::int16_t>();
      case Type::kUint16:
        return load<std::uint16_t>();
      case Type::kInt32:
        return load<std::int32_t>();
      case Type::kUint32:
        return load<std::uint32_t>();
      case Type::kFloat32:
        return load<float>();
      case Type::kFloat64:
        return load<double>();
    }
    return 0.0;
  }

  const std::string& path_;
  const std::string& data_;
  std::size_t pos_;
  bool ascii_;
  int line_;
};

// The file's bytes; a file that is not PLY is refused before all of it is read into memory.
std::string read_ply_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open mesh file for reading");
  char magic[4] = {};
  in.read(magic, 4);
  if (in.gcount() < 4 || std::string_view(magic, 3) != "ply" ||
      (magic[3] != '\n' && magic[3] != '\r'))
    throw InputError(FileLoc{path, 1, 1}, "not a PLY file (first line is not 'ply')");
  in.seekg(0);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Header {
  bool ascii = false;
  std::vector<Element> elements;
  std::size_t body = 0;  // where the body starts
  int lines = 0;         // header lines, end_header included
};

Element parse_element(std::istringstream& words, const std::string& text, const FileLoc& loc) {
  Element e;
  if (!(words >> e.name >> e.count) || e.count < 0)
    throw InputError(loc, "malformed element line '" + shorten(text) + "'");
  if (e.count > kMaxPlyElementCount)
    throw InputError(loc, "element '" + shorten(e.name) + "' declares " + std::to_string(e.count) +
                              " records, more than the limit of " +
                              std::to_string(kMaxPlyElementCount));
  return e;
}

Property parse_property(std::istringstream& words, const std::string& text, const FileLoc& loc) {
  Property p;
  std::string type;
  words >> type;
  if (type == "list") {
    std::string count_type, item_type;
    words >> count_type >> item_type >> p.name;
    p.is_list = true;
    if (!parse_type(count_type, &p.count_type) || !is_integer(p.count_type) ||
        !parse_type(item_type, &p.type))
      throw InputError(loc, "malformed list property '" + text + "'");
  } else {
    words >> p.name;
    if (!parse_type(type, &p.type)) throw InputError(loc, "unknown property type '" + type + "'");
  }
  if (p.name.empty()) throw InputError(loc, "property without a name");
  return p;
}

// The format line's: ascii (true) or binary_little_endian (false).
bool parse_format(std::istringstream& words, const FileLoc& loc) {
  std::string format;
  words >> format;
  if (format == "ascii") return true;
  if (format == "binary_little_endian") return false;
  throw InputError(
      loc, "unsupported PLY format '" + format + "' (expected ascii or binary_little_endian)");
}

Header parse_header(const std::string& path, const std::string& data) {
  Header h;
  auto next_line = [&](std::string* out) {
    if (h.body >= data.size()) return false;
    std::size_t end = data.find('\n', h.body);
    if (end == std::string::npos) end = data.size();
    *out = data.substr(h.body, end - h.body);
    if (!out->empty() && out->back() == '\r') out->pop_back();
    h.body = std::min(end + 1, data.size());
    ++h.lines;
    return true;
  };
  std::string text;
  if (!next_line(&text) || text != "ply")
    throw InputError(FileLoc{path, 1, 1}, "not a PLY file (first line is not 'ply')");
  bool have_format = false, ended = false;
  while (!ended && next_line(&text)) {
    std::istringstream words(text);
    std::string keyword;
    if (!(words >> keyword) || keyword == "comment" || keyword == "obj_info") continue;
    const FileLoc loc{path, h.lines, 1};
    if (keyword == "end_header") {
      ended = true;
    } else if (keyword == "format") {
      h.ascii = parse_format(words, loc);
      have_format = true;
    } else if (keyword == "element") {
      h.elements.push_back(parse_element(words, text, loc));
    } else if (keyword == "property") {
      if (h.elements.empty()) throw InputError(loc, "property before any element");
      h.elements.back().properties.push_back(parse_property(words, text, loc));
    } else {
      throw InputError(loc, "unknown PLY header keyword '" + keyword + "'");
    }
  }
  if (!ended) throw InputError(path + ": PLY header has no end_header");
  if (!have_format) throw InputError(path + ": PLY header has no format line");
  return h;
}

// Where an element's properties that the mesh needs are (-1 = absent).
struct Columns {
  int xyz[3] = {-1, -1, -1}, rgb[3] = {-1, -1, -1}, indices = -1;
};

Columns find_columns(const Element& e) {
  static const char* const kXyz[] = {"x", "y", "z"};
  static const char* const kRgb[] = {"red", "green", "blue"};
  Columns c;
  for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
    const std::string& n = e.properties[k].name;
    const bool list = e.properties[k].is_list;
    for (int i = 0; i < 3; ++i) {
      if (!list && n == kXyz[i]) c.xyz[i] = k;
      if (!list && n == kRgb[i]) c.rgb[i] = k;
    }
    if (list && (n == "vertex_indices" || n == "vertex_index")) c.indices = k;
  }
  return c;
}

// One record's values and the element it belongs to, as the body is read.
struct Record {
  const std::string& path;
  const std::string& what;  // "element 'NAME'", for messages
  long r;                   // the record's number
  std::string at() const { return what + " record " + std::to_string(r); }
};

// A list property's items, checked to be whole numbers; `face_indices`: also in the mesh's
// vertex range.
void read_list(BodyReader& body, const Property& p, const Record& rec, std::size_t file_size,
               bool face_indices, std::size_t vertices, std::vector<long>& items) {
  const double count = body.read(p.count_type, rec.what.c_str());
  if (!(count >= 0.0) || count != std::floor(count))
    throw InputError(rec.path + ": invalid list length in " + rec.at());
  // Every item takes at least a byte: a longer list cannot be in the file (and 1e300 would not
  // fit the loop counter).
  if (count > static_cast<double>(file_size))
    throw InputError(rec.path + ": list length " + format_limit(count) + " in " + rec.at() +
                     " is longer than the file");
  items.clear();
  for (long i = 0; i < static_cast<long>(count); ++i) {
    const double v = body.read(p.type, rec.what.c_str());
    if (v != std::floor(v) || !std::isfinite(v))
      throw InputError(rec.path + ": non-integer vertex index in " + rec.at());
    // Out of range (also for long) before it is converted: 1e300 must be printed as such.
    if (face_indices && !(v >= 0 && v < static_cast<double>(vertices)))
      throw InputError(rec.path + ": face " + std::to_string(rec.r) + " has vertex index " +
                       format_limit(v) + " out of range [0, " + std::to_string(vertices) + ")");
    items.push_back(v >= -1e18 && v <= 1e18 ? static_cast<long>(v) : -1);
  }
}

// A face's polygon, as a fan of triangles.
void add_face(const std::vector<long>& polygon, const Record& rec, TriangleMesh& mesh) {
  if (polygon.size() < 3)
    throw InputError(rec.path + ": face " + std::to_string(rec.r) + " has fewer than 3 vertices");
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    for (long idx : {polygon[0], polygon[i], polygon[i + 1]})
      if (idx < 0 || idx >= static_cast<long>(mesh.vertices.size()) || idx > INT_MAX)
        throw InputError(rec.path + ": face " + std::to_string(rec.r) + " has vertex index " +
                         std::to_string(idx) + " out of range [0, " +
                         std::to_string(mesh.vertices.size()) + ")");
    mesh.triangles.emplace_back(static_cast<int>(polygon[0]), static_cast<int>(polygon[i]),
                                static_cast<int>(polygon[i + 1]));
  }
}

// A vertex record's position (checked) and, if the element has them, its colour.
void add_vertex(const std::vector<double>& scalars, const Element& e, const Columns& c,
                bool has_color, const Record& rec, TriangleMesh& mesh) {
  const Eigen::Vector3d v(scalars[c.xyz[0]], scalars[c.xyz[1]], scalars[c.xyz[2]]);
  if (!v.allFinite())
    throw InputError(rec.path + ": vertex " + std::to_string(rec.r) +
                     " has a non-finite coordinate");
  if (!(v.cwiseAbs().maxCoeff() <= kMaxMeshCoordinate))
    throw InputError(rec.path + ": vertex " + std::to_string(rec.r) + " has coordinate " +
                     format_limit(v.cwiseAbs().maxCoeff()) + ", out of range (at most " +
                     format_limit(kMaxMeshCoordinate) + " in magnitude)");
  mesh.vertices.push_back(v);
  if (!has_color) return;
  Eigen::Vector3f color;
  for (int i = 0; i < 3; ++i) {
    const double s = is_integer(e.properties[c.rgb[i]].type) ? 1.0 / 255.0 : 1.0;
    color[i] = static_cast<float>(scalars[c.rgb[i]] * s);
  }
  mesh.colors.push_back(color);
}

// Reads all records of e; vertices and faces go into the mesh, other elements are skipped.
void read_element(BodyReader& body, const Element& e, const std::string& path,
                  std::size_t file_size, TriangleMesh& mesh) {
  const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
  const Columns c = find_columns(e);
  if (is_vertex && (c.xyz[0] < 0 || c.xyz[1] < 0 || c.xyz[2] < 0))
    throw InputError(path + ": PLY vertex element lacks x, y or z");
  if (is_face && c.indices < 0)
    throw InputError(path + ": PLY face element has no vertex_indices list");
  const bool has_color = is_vertex && c.rgb[0] >= 0 && c.rgb[1] >= 0 && c.rgb[2] >= 0;
  const std::string what = "element '" + e.name + "'";
  std::vector<double> scalars(e.properties.size());
  std::vector<long> polygon;
  if (e.properties.empty()) return;  // nothing to read, however many records it declares
  for (long r = 0; r < e.count; ++r) {
    const Record rec{path, what, r};
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (!p.is_list) {
        scalars[k] = body.read(p.type, what.c_str());
        continue;
      }
      const bool face_indices = is_face && static_cast<int>(k) == c.indices;
      read_list(body, p, rec, file_size, face_indices, mesh.vertices.size(), polygon);
      if (face_indices) add_face(polygon, rec, mesh);
    }
    if (is_vertex) add_vertex(scalars, e, c, has_color, rec, mesh);
  }
}

}  // namespace

TriangleMesh read_ply(const std::string& path) {
  const std::string data = read_ply_bytes(path);
  const Header header = parse_header(path, data);
  TriangleMesh mesh;
  BodyReader body(path, data, header.body, header.ascii, header.lines + 1);
  for (const Element& e : header.elements) read_element(body, e, path, data.size(), mesh);
  return mesh;
}

}  // namespace pba
