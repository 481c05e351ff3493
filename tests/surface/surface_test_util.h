// Helpers for the surface tests: a small scene from a job text, the simulator built from it,
// surfels turned into a splat frame, and connected components of a point set.
#pragma once

#include <glm/glm.hpp>
#include <numeric>
#include <string>

#include "../render/render_test_util.h"
#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "render/splat_frame.h"
#include "sim/point_hash.h"
#include "sim/simulator.h"
#include "surface/surfels.h"

namespace pba::test {

// One or more objects (each an [[object]] block) with no gravity and no ground.
inline Scene scene_from(const std::string& objects) {
  const std::string text = "[simulation]\nduration = 0.1\ngravity = [0.0, 0.0, 0.0]\nseed = 3\n" +
                           objects + "\n[render]\nwidth = 96\nheight = 96\n";
  return build_scene(parse_job(text, "test.toml"));
}

inline std::string sphere_object(double radius, const char* position, double spacing,
                                 const char* color = "[0.8, 0.3, 0.2]") {
  return "[[object]]\nshape = \"sphere\"\nsize = [" + std::to_string(radius) +
         "]\nposition = " + position + "\nphyxel_spacing = " + std::to_string(spacing) +
         "\ncolor = " + color + "\n";
}

inline SplatFrame splats(const Surfels& s) {
  SplatFrame f;
  const auto g = [](const Vec3& v) {
    return glm::vec3(static_cast<float>(v.x()), static_cast<float>(v.y()),
                     static_cast<float>(v.z()));
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    f.centers.push_back(g(s.center[i]));
    f.axis_u.push_back(g(s.axis_u[i]));
    f.axis_v.push_back(g(s.axis_v[i]));
    f.colors.push_back(glm::vec3(s.color[i].x(), s.color[i].y(), s.color[i].z()));
  }
  return f;
}

// Component label of every point, linking points closer than `link`; labels 0..count-1.
inline std::vector<int> components(const std::vector<Vec3>& pts, double link, int* count) {
  std::vector<int> parent(pts.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const PointHash hash(pts, link);
  for (std::size_t i = 0; i < pts.size(); ++i)
    hash.for_each_within(pts[i], link, [&](std::uint32_t j, double) {
      const int a = find(static_cast<int>(i)), b = find(static_cast<int>(j));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    });
  std::vector<int> label(pts.size(), -1), id(pts.size(), -1);
  *count = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const int r = find(static_cast<int>(i));
    if (id[r] < 0) id[r] = (*count)++;
    label[i] = id[r];
  }
  return label;
}

}  // namespace pba::test

#include <functional>
#include <glm/gtc/matrix_transform.hpp>

#include "render/splat_renderer.h"

namespace pba::test {

struct SilhouetteCount {
  int inside = 0;  // pixels whose ray meets the solid
  int holes = 0;   // of those, pixels left at the (white) background
};

// Renders `frame` from `eye` looking at the origin (fov 40 degrees, square image) and
// compares with the silhouette of the solid `inside(q)`, found by marching each pixel's ray.
inline SilhouetteCount silhouette_holes(SplatRenderer& renderer, const SplatFrame& frame,
                                        const glm::vec3& eye,
                                        const std::function<bool(const glm::dvec3&)>& inside) {
  Camera camera;
  camera.position = eye;
  camera.target = {0, 0, 0};
  camera.fov_y_degrees = 40;
  const Image image = renderer.render(frame, camera);
  const glm::dvec3 e(eye), f = glm::normalize(-e);
  const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
  const glm::dvec3 u = glm::cross(r, f);
  const double t = std::tan(0.5 * glm::radians(40.0));
  const double dist = glm::length(e);
  SilhouetteCount c;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double nx = (x + 0.5) / image.width * 2 - 1, ny = 1 - (y + 0.5) / image.height * 2;
      const glm::dvec3 dir = glm::normalize(f + nx * t * r + ny * t * u);
      bool hit = false;
      for (double s = dist - 0.4; s < dist + 0.4 && !hit; s += 0.002) hit = inside(e + s * dir);
      c.inside += hit;
      c.holes += hit && is_white(image, x, y);
    }
  return c;
}

inline RenderSettings small_render() {
  RenderSettings settings;
  settings.width = 96;
  settings.height = 96;
  settings.ground = false;
  settings.shadows = false;
  return settings;
}

}  // namespace pba::test

#include <cstdlib>

#include "video/png_io.h"

namespace pba::test {

// With PBA_DEBUG_DIR set, writes the frame seen from `eye` to $PBA_DEBUG_DIR/<name>.png.
inline void debug_png(const std::string& name, const SplatFrame& frame, const glm::vec3& eye,
                      int size = 400) {
  const char* dir = std::getenv("PBA_DEBUG_DIR");
  if (!dir) return;
  RenderSettings settings = small_render();
  settings.width = settings.height = size;
  SplatRenderer renderer(settings);
  Camera camera;
  camera.position = eye;
  camera.target = {0, 0, 0};
  write_png(std::string(dir) + "/" + name + ".png", renderer.render(frame, camera));
}

}  // namespace pba::test
