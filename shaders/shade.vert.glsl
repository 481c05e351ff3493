#version 450 core
// One full-screen triangle for the normalization and shading pass. Where only the ground can
// show (PBA_SPLATS 0) its shaded colour is the same at every pixel (no shadows, no specular),
// and where nothing can (PBA_BACKGROUND_ONLY) so is the output: the vertex shader computes
// them with the fragment shader's code (same bits), once per vertex instead of per pixel (on
// llvmpipe the tone curve's three exp, or the sRGB transfer's three pow, per pixel were a
// large part of the pass).
#if PBA_GROUND && !PBA_SPLATS || PBA_BACKGROUND_ONLY
#include "shade_lighting.glsl"
#endif
#if PBA_GROUND && !PBA_SPLATS
flat out vec3 v_ground_radiance;
#endif
#if PBA_BACKGROUND_ONLY
flat out vec3 v_background_srgb;
#endif

void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
#if PBA_GROUND && !PBA_SPLATS
  // The ground's point only enters the specular term, which is 0 here.
  v_ground_radiance = filmic(shade(vec3(0.0, 0.0, -1.0), u_ground_normal, u_ground_color, 0.0));
#endif
#if PBA_BACKGROUND_ONLY
  v_background_srgb = linear_to_srgb(u_background);
#endif
}
