// Synthetic splat frames and pixel helpers shared by the render tests.
#pragma once

#include <cmath>
#include <glm/glm.hpp>

#include "render/render_settings.h"
#include "render/splat_frame.h"
#include "util/image.h"

namespace pba::test {

// Exact sRGB transfer of a linear value in [0, 1], as 0..255.
inline double srgb255(double c) {
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
  return 255.0 * s;
}

// A w×h frame of the objects alone: no ground, no shadow map.
inline RenderSettings bare_settings(int w, int h) {
  RenderSettings s;
  s.width = w;
  s.height = h;
  s.ground = false;
  s.shadows = false;
  return s;
}

inline bool is_white(const Image& im, int x, int y) {
  const auto* p = im.pixel(x, y);
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

// Adds a splat with centre c, unit normal n (outward) and circular radius r.
inline void add_splat(SplatFrame& f, glm::vec3 c, glm::vec3 n, float r, glm::vec3 color) {
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 t = glm::normalize(glm::cross(helper, n));
  f.centers.push_back(c);
  f.axis_u.push_back(t * r);
  f.axis_v.push_back(glm::cross(n, t) * r);  // cross(u, v) points along n
  f.colors.push_back(color);
}

// Fibonacci sampling of a sphere; splat radius chosen for about `overlap`× coverage.
inline SplatFrame fibonacci_sphere(int n, glm::vec3 center, float radius, glm::vec3 color,
                                   float overlap = 2.0f) {
  SplatFrame f;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  const float area_per_splat = 4.0f * static_cast<float>(M_PI) * radius * radius / n;
  const float r = std::sqrt(overlap * area_per_splat / static_cast<float>(M_PI));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n;
    const double ring = std::sqrt(1.0 - y * y);
    const double phi = golden * i;
    const glm::vec3 normal(static_cast<float>(std::cos(phi) * ring), static_cast<float>(y),
                           static_cast<float>(std::sin(phi) * ring));
    add_splat(f, center + radius * normal, normal, r, color);
  }
  return f;
}

}  // namespace pba::test
