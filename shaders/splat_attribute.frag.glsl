#version 450 core
// Pass 2: additive Gaussian-weighted colour, normal and eye depth into float targets, over
// the footprint splat_footprint.frag.glsl computes.

#include "splat_footprint.frag.glsl"

flat in vec3 v_color;
flat in vec3 v_normal;

layout(location = 0) out vec4 o_color;   // (Σ w·rgb, Σ w)
layout(location = 1) out vec4 o_normal;  // (Σ w·c·n, Σ w·z_eye)

#ifndef PBA_EDGE_AA
#define PBA_EDGE_AA 0
#endif

// σ² in units of the splat radius (render/splat_constants.h).
const float kGaussian = 1.0 / (2.0 * float(PBA_GAUSSIAN_SIGMA2));

void main() {
  float r2, z_eye;
  vec2 st = footprint_st(z_eye);
#if PBA_EDGE_AA
  // d(s, t)/dx, d(s, t)/dy, taken before any fragment of the quad is discarded.
#if PBA_POINTS
  mat2 j = mat2(v_inv_jacobian.xy, v_inv_jacobian.zw);
#else
  mat2 j = mat2(dFdx(st), dFdy(st));
#endif
#endif
  if (!in_footprint(st, r2)) discard;
  float w = exp(-kGaussian * r2);
#if PBA_EDGE_AA
  // Edge anti-aliasing: the normal's length carries the blended splats' mean reach c
  // (pixel_coverage), by which shade.frag.glsl blends the pixels at an outline.
  float c = pixel_coverage(st, j);
#else
  float c = 1.0;
#endif
#if PBA_POINTS
  write_point_depth(z_eye);
#endif
  o_color = vec4(v_color * w, w);
  o_normal = vec4(v_normal * (w * c), z_eye * w);
}
