#version 450 core
// The rectangles of one shading region (render/shading_regions.h), two triangles each, for the
// normalization and shading pass. Where only the ground can show without shadows
// (PBA_SPLATS 0, PBA_SHADOWS 0) its shaded colour is the same at every pixel (no specular),
// where only the ground's inner disc can (PBA_INNER_GROUND) so is the output, and where
// nothing can (PBA_BACKGROUND_ONLY) too: the vertex shader computes them with the fragment
// shader's code (same bits), once per vertex instead of per pixel (on llvmpipe the tone
// curve's three exp, or the sRGB transfer's three pow, per pixel were a large part of the
// pass).
#ifndef PBA_INNER_GROUND
#define PBA_INNER_GROUND 0
#endif
#define PBA_GROUND_COLOUR (PBA_GROUND && !PBA_SPLATS && !PBA_SHADOWS)
#define PBA_ONE_COLOUR (PBA_INNER_GROUND || PBA_BACKGROUND_ONLY)
#if PBA_GROUND_COLOUR || PBA_ONE_COLOUR
#include "shade_lighting.glsl"
#endif
#if PBA_GROUND_COLOUR
flat out vec3 v_ground_radiance;
#endif
#if PBA_ONE_COLOUR
flat out vec3 v_srgb;  // the output
#endif

layout(location = 0) in vec2 a_pixel;  // a corner, window coordinates: whole pixels
uniform vec2 u_viewport;
uniform float u_ground_radius;

void main() {
  gl_Position = vec4(a_pixel / u_viewport * 2.0 - 1.0, 0.0, 1.0);
#if PBA_GROUND_COLOUR
  // The ground's point only enters the specular term, which is 0 here.
  vec3 ground_radiance =
      filmic(shade(vec3(0.0, 0.0, -1.0), u_ground_normal, u_ground_color, 0.0));
  v_ground_radiance = ground_radiance;
#endif
#if PBA_INNER_GROUND
  // The fragment shader's fade and mix at a distance from the disc's centre under R/2: the
  // fade is exactly 1 there, computed rather than folded so that the mix rounds alike.
  float fade = 1.0 - smoothstep(0.5 * u_ground_radius, u_ground_radius, 0.0);
  v_srgb = linear_to_srgb(mix(u_background, ground_radiance, fade));
#elif PBA_BACKGROUND_ONLY
  v_srgb = linear_to_srgb(u_background);
#endif
}
