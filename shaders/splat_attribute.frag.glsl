#version 450 core
// Pass 2: additive Gaussian-weighted colour, normal and eye depth into float targets.
// r = min(r_3d, r_2d) is BHZK05's approximation of the EWA screen-space prefilter. With
// PBA_POINTS (splat_point.vert.glsl) the splat parameters and the depth come from the pixel
// offset; otherwise they are interpolated over the quad (splat.vert.glsl).

#if PBA_POINTS
flat in vec4 v_inv_jacobian;
flat in vec3 v_depth;
flat in vec2 v_quad;
uniform mat4 u_proj;
#else
in vec2 v_st;
in float v_z_eye;
#endif
flat in vec3 v_color;
flat in vec3 v_normal;
flat in vec2 v_center_px;

uniform float u_prefilter_px;

layout(location = 0) out vec4 o_color;   // (Σ w·rgb, Σ w)
layout(location = 1) out vec4 o_normal;  // (Σ w·n, Σ w·z_eye)

const float kGaussian = 1.0 / (2.0 * 0.316);  // σ² = 0.316 in units of the splat radius

void main() {
  vec2 d = gl_FragCoord.xy - v_center_px;
#if PBA_POINTS
  vec2 st = mat2(v_inv_jacobian.xy, v_inv_jacobian.zw) * d;
  float z_eye = v_depth.x + dot(clamp(st, -16.0, 16.0), v_depth.yz);  // edge-on: st is huge
#else
  vec2 st = v_st;
  float z_eye = v_z_eye;
#endif
  float r2 = min(dot(st, st), dot(d, d) / (u_prefilter_px * u_prefilter_px));
#if PBA_POINTS
  if (r2 > 1.0 || any(greaterThan(abs(st), v_quad))) discard;
#else
  if (r2 > 1.0) discard;
#endif
  float w = exp(-kGaussian * r2);
#if PBA_POINTS
  gl_FragDepth = 0.5 * (u_proj[2][2] * z_eye + u_proj[3][2]) /
                     (u_proj[2][3] * z_eye + u_proj[3][3]) + 0.5;
#endif
  o_color = vec4(v_color * w, w);
  o_normal = vec4(v_normal * w, z_eye * w);
}
