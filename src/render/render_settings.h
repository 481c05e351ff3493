// What the splat renderer draws besides the splats: image size, background, lights, ground,
// shadows. The defaults a job file can set are util/render_limits.h's; the rest live here.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "util/render_limits.h"

namespace pba {

struct DirectionalLight {
  // Travel direction of the light, world space.
  glm::vec3 direction{render_default::light_direction[0], render_default::light_direction[1],
                      render_default::light_direction[2]};
  glm::vec3 color{render_default::light_color[0], render_default::light_color[1],
                  render_default::light_color[2]};  // linear RGB
  float intensity = render_default::light_intensity;
};

struct RenderSettings {
  int width = render_default::width, height = render_default::height;
  // Supersampling: 1, 4 (2×2) or 16 (4×4) samples per pixel, rendered at that many times the
  // pixels and box-filtered in linear RGB.
  int samples = render_default::samples;
  glm::vec3 background{render_default::background[0], render_default::background[1],
                       render_default::background[2]};  // linear RGB

  // A finite ground plane around the scene that fades softly into the background.
  bool ground = render_default::ground;
  glm::vec3 ground_point{0, 0, 0}, ground_normal{0, 1, 0};
  glm::vec3 ground_color{0.8f};  // linear RGB albedo

  bool shadows =
      render_default::shadows;  // shadow map from lights[0] onto the ground and the splats
  int shadow_map_size = 1024;   // texels per side

  std::vector<DirectionalLight> lights;  // empty = one default key light
  float ambient = 0.2f;                  // ambient radiance, times the albedo
  float specular = 0.15f;                // Blinn–Phong specular strength (0 = Lambert only)
  float shininess = 40;
  // Shaded radiance is scaled by `exposure`, then passes a filmic shoulder (linear up to
  // kToneKnee, rolling off smoothly towards 1) so that lit surfaces keep their shading instead
  // of clipping; the background colour is shown as given.
  float exposure = render_default::exposure;

  // Shade in rectangles with cheaper shader variants where no splat, ground or shadow can show
  // (shading_regions.h); false draws the full variant on every pixel (tests compare the two).
  bool shading_regions = true;
  // Coverage-based edge anti-aliasing in the shading pass (shaders/shade.frag.glsl), the job's
  // [render] edge_antialiasing; drawn only in the tiles that may hold an outline
  // (shading_regions.h). On by default since the eighth round (docs/render-quality.md).
  bool edge_antialiasing = true;

  // Measure each pass (SplatRenderer::last_pass_ms); costs some overlap between passes.
  bool time_passes = false;

  // Empty: shaders embedded at build time. Otherwise *.glsl files are loaded from this folder
  // (a missing file is an InputError naming it).
  std::string shader_dir;
};

}  // namespace pba
