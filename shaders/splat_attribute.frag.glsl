#version 450 core
// Pass 2: additive Gaussian-weighted colour, normal and eye depth into float targets, over
// the footprint splat_footprint.frag.glsl computes.

#include "splat_footprint.frag.glsl"

flat in vec3 v_color;
flat in vec3 v_normal;

layout(location = 0) out vec4 o_color;   // (Σ w·rgb, Σ w)
layout(location = 1) out vec4 o_normal;  // (Σ w·n, Σ w·z_eye)

const float kGaussian = 1.0 / (2.0 * 0.316);  // σ² = 0.316 in units of the splat radius

void main() {
  float r2, z_eye;
  if (!in_footprint(r2, z_eye)) discard;
  float w = exp(-kGaussian * r2);
#if PBA_POINTS
  write_point_depth(z_eye);
#endif
  o_color = vec4(v_color * w, w);
  o_normal = vec4(v_normal * w, z_eye * w);
}
