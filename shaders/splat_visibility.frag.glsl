#version 450 core
// Pass 1 (and the shadow map): depth of the (pushed-back) splat ellipse only.

#include "splat_footprint.frag.glsl"

void main() {
  float r2, z_eye;
  vec2 st = footprint_st(z_eye);
  if (!in_footprint(st, r2)) discard;
#if PBA_POINTS
  write_point_depth(z_eye);
#endif
}
