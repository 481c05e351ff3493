// Included by shade.frag.glsl and shade.vert.glsl: the lights, the ground's material, the
// shadow map, the shading and tone curve of a surface point (in eye space), and the sRGB
// transfer.

uniform vec3 u_light_to[PBA_LIGHT_COUNT];  // unit vector towards each light
uniform vec3 u_light_radiance[PBA_LIGHT_COUNT];
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
uniform float u_exposure;
uniform vec3 u_background;

uniform vec3 u_ground_normal;  // unit
uniform vec3 u_ground_color;

uniform sampler2DShadow u_shadow_map;
uniform mat4 u_eye_to_shadow;         // eye space → shadow texture (uv, depth)
uniform float u_shadow_texel;         // one shadow texel in uv
uniform float u_shadow_normal_offset;  // eye-space units
uniform float u_shadow_bias;          // shadow-depth units
// 1 = lit, 0 = in shadow. Four taps of hardware 2×2 PCF one texel apart: a smooth 4×4
// texel footprint (each tap costs a lot on llvmpipe).
float light0_visibility(vec3 p, vec3 n) {
#if !PBA_SHADOWS
  return 1.0;
#endif
  vec4 s = u_eye_to_shadow * vec4(p + n * u_shadow_normal_offset, 1.0);
  vec3 uvz = s.xyz / s.w;
  // Outside the map nothing casts a shadow; a receiver beyond its far plane (the ground)
  // is behind every caster.
  if (any(lessThan(uvz.xy, vec2(0.0))) || any(greaterThan(uvz.xy, vec2(1.0)))) return 1.0;
  float ref = min(uvz.z, 1.0) - u_shadow_bias;
  float t = u_shadow_texel;
  return 0.25 * (texture(u_shadow_map, vec3(uvz.xy + vec2(-t, -t), ref)) +
                 texture(u_shadow_map, vec3(uvz.xy + vec2(t, -t), ref)) +
                 texture(u_shadow_map, vec3(uvz.xy + vec2(-t, t), ref)) +
                 texture(u_shadow_map, vec3(uvz.xy + vec2(t, t), ref)));
}

vec3 shade(vec3 p, vec3 n, vec3 albedo, float specular) {
  vec3 to_eye = normalize(-p);
  vec3 result = albedo * u_ambient;
  for (int i = 0; i < PBA_LIGHT_COUNT; ++i) {
    float lambert = dot(n, u_light_to[i]);
    if (lambert <= 0.0) continue;
    float visible = i == 0 ? light0_visibility(p, n) : 1.0;
    vec3 h = normalize(u_light_to[i] + to_eye);
    float spec = specular * pow(max(dot(n, h), 0.0), u_shininess);
    result += u_light_radiance[i] * visible * (albedo * lambert + vec3(spec));
  }
  return result;
}

// Tone curve: exposure, then linear up to the knee and an exponential shoulder above it that
// meets the line with the same slope and approaches 1, so a lit surface keeps its gradients
// where a clamp would flatten it to white.
const float kToneKnee = 0.6;
vec3 filmic(vec3 c) {
  c *= u_exposure;
  float span = 1.0 - kToneKnee;
  return min(c, vec3(kToneKnee)) + span * (1.0 - exp(-max(c - kToneKnee, 0.0) / span));
}

vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
