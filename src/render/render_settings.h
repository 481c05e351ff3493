// What the splat renderer draws besides the splats: image size, background, lights, ground,
// shadows. Every rendering default lives here.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace pba {

struct DirectionalLight {
  glm::vec3 direction{-0.4f, -1.0f, -0.6f};  // travel direction of the light, world space
  glm::vec3 color{1};                        // linear RGB
  float intensity = 1;
};

struct RenderSettings {
  int width = 1280, height = 720;
  // Supersampling: 1, 4 (2×2) or 16 (4×4) samples per pixel, rendered at that many times the
  // pixels and box-filtered in linear RGB.
  int samples = 1;
  glm::vec3 background{1, 1, 1};  // linear RGB

  // A finite ground plane around the scene that fades softly into the background.
  bool ground = true;
  glm::vec3 ground_point{0, 0, 0}, ground_normal{0, 1, 0};
  glm::vec3 ground_color{0.8f};  // linear RGB albedo

  bool shadows = true;         // shadow map from lights[0] onto the ground and the splats
  int shadow_map_size = 1024;  // texels per side

  std::vector<DirectionalLight> lights;  // empty = one default key light
  float ambient = 0.2f;                  // ambient radiance, times the albedo
  float specular = 0.15f;                // Blinn–Phong specular strength (0 = Lambert only)
  float shininess = 40;
  // Shaded radiance is scaled by `exposure`, then passes a filmic shoulder (linear up to
  // kToneKnee, rolling off smoothly towards 1) so that lit surfaces keep their shading instead
  // of clipping; the background colour is shown as given.
  float exposure = 1;

  // Shade in rectangles with cheaper shader variants where no splat, ground or shadow can show
  // (shading_regions.h); false draws the full variant on every pixel (tests compare the two).
  bool shading_regions = true;

  // Measure each pass (SplatRenderer::last_pass_ms); costs some overlap between passes.
  bool time_passes = false;

  // Empty: shaders embedded at build time. Otherwise *.glsl files are loaded from this folder
  // (a missing file is an InputError naming it).
  std::string shader_dir;
};

}  // namespace pba
