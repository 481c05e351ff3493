#version 450 core
// Pass 1 (and the shadow map): depth of the (pushed-back) splat ellipse only. With
// PBA_POINTS (splat_point.vert.glsl) the splat parameters and the depth come from the pixel
// offset; otherwise they are interpolated over the quad (splat.vert.glsl).

uniform float u_prefilter_px;

#if PBA_POINTS
flat in vec2 v_center_px;
flat in vec4 v_inv_jacobian;
flat in vec3 v_depth;
flat in vec2 v_quad;
uniform mat4 u_proj;
#else
in vec2 v_st;
flat in vec2 v_center_px;
#endif

void main() {
  vec2 d = gl_FragCoord.xy - v_center_px;
#if PBA_POINTS
  vec2 st = mat2(v_inv_jacobian.xy, v_inv_jacobian.zw) * d;
#else
  vec2 st = v_st;
#endif
  float r2 = min(dot(st, st), dot(d, d) / (u_prefilter_px * u_prefilter_px));
#if PBA_POINTS
  if (r2 > 1.0 || any(greaterThan(abs(st), v_quad))) discard;
#else
  if (r2 > 1.0) discard;
#endif
#if PBA_POINTS
  float z = v_depth.x + dot(clamp(st, -16.0, 16.0), v_depth.yz);  // edge-on: st is huge
  gl_FragDepth = 0.5 * (u_proj[2][2] * z + u_proj[3][2]) / (u_proj[2][3] * z + u_proj[3][3]) + 0.5;
#endif
}
