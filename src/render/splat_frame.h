// One frame of point data for the splat renderer, all in world space. The renderer knows
// nothing else about where the points come from (surfels, phyxels, scans).
#pragma once

#include <glm/vec3.hpp>
#include <vector>

namespace pba {

struct SplatClip {
  glm::vec3 a{0.0f}, b{0.0f};
};

struct SplatFrame {
  // Per splat: centre, tangent axes already scaled by the radii (the ellipse is
  // c + s·u + t·v with s² + t² ≤ 1), linear RGB colour. normal = normalize(cross(u, v)).
  std::vector<glm::vec3> centers, axis_u, axis_v, colors;
  // Per splat two clip lines (a, b, c) in its parameters: the splat keeps a·s + b·t <= c;
  // (0, 0, 0) clips nothing (surface/surfels.h ClipLines). Empty: no splat is clipped.
  std::vector<SplatClip> clips;
  // Optional small shaded spheres (phyxel debug view).
  std::vector<glm::vec3> sphere_centers, sphere_colors;
  std::vector<float> sphere_radii;
  // Optional shaded triangles, three vertices each, with per-vertex normals and linear RGB
  // colours (the mesh reference of the picture-quality measurement, pipeline/render_quality.h).
  std::vector<glm::vec3> triangle_vertices, triangle_normals, triangle_colors;
};

}  // namespace pba
