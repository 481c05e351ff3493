#version 450 core
// One full-screen triangle for the normalization and shading pass. Where only the ground can
// show (PBA_SPLATS 0) its shaded colour is the same at every pixel (no shadows, no specular):
// the vertex shader computes it with the fragment shader's code, for the fragments to blend
// with the background (on llvmpipe its three exp per pixel were a large part of the pass).
#if PBA_GROUND && !PBA_SPLATS
#include "shade_lighting.glsl"
flat out vec3 v_ground_radiance;
#endif

void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
#if PBA_GROUND && !PBA_SPLATS
  // The ground's point only enters the specular term, which is 0 here.
  v_ground_radiance = filmic(shade(vec3(0.0, 0.0, -1.0), u_ground_normal, u_ground_color, 0.0));
#endif
}
