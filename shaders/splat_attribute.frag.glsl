#version 450 core
// Pass 2: additive Gaussian-weighted colour, normal and eye depth into float targets.
// r = min(r_3d, r_2d) is BHZK05's approximation of the EWA screen-space prefilter.

in vec2 v_st;
in float v_z_eye;
flat in vec3 v_color;
flat in vec3 v_normal;
flat in vec2 v_center_px;

uniform float u_prefilter_px;

layout(location = 0) out vec4 o_color;   // (Σ w·rgb, Σ w)
layout(location = 1) out vec4 o_normal;  // (Σ w·n, Σ w·z_eye)

const float kGaussian = 1.0 / (2.0 * 0.316);  // σ² = 0.316 in units of the splat radius

void main() {
  vec2 d = gl_FragCoord.xy - v_center_px;
  float r2 = min(dot(v_st, v_st), dot(d, d) / (u_prefilter_px * u_prefilter_px));
  if (r2 > 1.0) discard;
  float w = exp(-kGaussian * r2);
  o_color = vec4(v_color * w, w);
  o_normal = vec4(v_normal * w, v_z_eye * w);
}
