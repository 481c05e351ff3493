// Off-screen EWA surface splatting (Botsch, Hornung, Zwicker, Kobbelt, SPBG 2005):
// (1) visibility pass, depth of splats pushed back by ε ∝ radius; (2) attribute pass,
// additive Gaussian-weighted colour/normal/depth into float targets; (3) normalization and
// deferred Blinn–Phong, with a shadow map from lights[0], an analytic ground plane and
// sRGB output. Small splats are drawn as points, the others as quads (splat_culling.h).
// The per-stage details are in shaders/*.glsl.
#pragma once

#include <memory>
#include <string>

#include "render/camera.h"
#include "render/gl_context.h"
#include "render/render_settings.h"
#include "render/splat_frame.h"
#include "util/image.h"

namespace pba {

// Wall time of the last render() and, with RenderSettings::time_passes, of each pass
// (glFinish after each), milliseconds.
// `upload` covers spheres and view set-up; each splat pass includes culling and uploading
// the splats it draws.
struct PassTimes {
  double upload = 0, shadow = 0, visibility = 0, attribute = 0, shade = 0, readback = 0;
  double total = 0;
};

// The pixels of the last render() that each shading variant drew (shading_regions.h): splats
// with shadows, splats without, the ground with shadows, the ground, its one-colour inner
// disc, the background.
struct ShadedPixels {
  long shadowed = 0, lit = 0, ground_shadowed = 0, ground = 0, inner_ground = 0, background = 0;
  long outline = 0;  // of shadowed + lit: with edge anti-aliasing (shading_regions.h)
};

struct SplatRendererGl;  // GL object names (splat_renderer.cpp); keeps GL headers out of here

class SplatRenderer {
 public:
  // Creates its own GL context and FBOs; only the creating thread may use the renderer.
  explicit SplatRenderer(const RenderSettings& settings);
  ~SplatRenderer();
  SplatRenderer(const SplatRenderer&) = delete;
  SplatRenderer& operator=(const SplatRenderer&) = delete;

  // sRGB RGBA8, row 0 = top. Deterministic: the same frame gives the same bytes.
  Image render(const SplatFrame& frame, const Camera& camera);

  // GL_RENDERER, GL_VERSION and the GLSL version.
  std::string gl_description() const;

  const PassTimes& last_pass_ms() const { return times_; }
  const ShadedPixels& last_shaded_pixels() const { return shaded_; }

 private:
  RenderSettings settings_;
  std::unique_ptr<GlContext> context_;  // declared first: destroyed last
  std::unique_ptr<SplatRendererGl> gl_;
  PassTimes times_;
  ShadedPixels shaded_;
};

}  // namespace pba
