#version 450 core
// Pass 1 (and the shadow map): depth of the (pushed-back) splat ellipse only.

in vec2 v_st;
flat in vec2 v_center_px;

uniform float u_prefilter_px;

void main() {
  vec2 d = gl_FragCoord.xy - v_center_px;
  float r2 = min(dot(v_st, v_st), dot(d, d) / (u_prefilter_px * u_prefilter_px));
  if (r2 > 1.0) discard;
}
