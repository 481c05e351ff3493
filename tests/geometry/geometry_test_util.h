// Helpers shared by the geometry tests: fixture paths, a triangulated sphere, error matching.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "tests/test_paths.h"
#include "util/error.h"

namespace pba::test {

inline std::string geometry_data(const std::string& name) {
  return std::string(PBA_SOURCE_DIR) + "/tests/geometry/data/" + name;
}
inline std::string bunny_path() {
  return std::string(PBA_SOURCE_DIR) + "/assets/bunny.obj";
}

// Runs `f`, expects an InputError whose message contains every one of `parts`.
inline void expect_input_error(const std::function<void()>& f,
                               const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& part : parts)
      EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
  }
}

// Latitude-longitude sphere: 2 poles and (rings x segments) vertices, outward triangles.
inline TriangleMesh make_uv_sphere(double radius, int rings, int segments) {
  TriangleMesh m;
  const double pi = std::numbers::pi;
  m.vertices.emplace_back(0.0, radius, 0.0);
  for (int r = 1; r <= rings; ++r) {
    const double theta = pi * r / (rings + 1);
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * pi * s / segments;
      m.vertices.emplace_back(radius * std::sin(theta) * std::cos(phi), radius * std::cos(theta),
                              radius * std::sin(theta) * std::sin(phi));
    }
  }
  m.vertices.emplace_back(0.0, -radius, 0.0);
  const int bottom = static_cast<int>(m.vertices.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    m.triangles.emplace_back(0, at(1, s + 1), at(1, s));
    m.triangles.emplace_back(bottom, at(rings, s), at(rings, s + 1));
    for (int r = 1; r < rings; ++r) {
      m.triangles.emplace_back(at(r, s), at(r, s + 1), at(r + 1, s + 1));
      m.triangles.emplace_back(at(r, s), at(r + 1, s + 1), at(r + 1, s));
    }
  }
  return m;
}

}  // namespace pba::test
