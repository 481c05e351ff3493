#version 450 core
// Pass 3: normalize the accumulated attributes, then deferred Blinn–Phong for each
// directional light plus ambient, a shadow map from light 0, an analytic ground plane
// (ray cast per pixel, fading into the background) and the exact linear → sRGB transfer.
// Everything is in eye space.

uniform sampler2D u_color_sum;   // (Σ w·rgb, Σ w)
uniform sampler2D u_normal_sum;  // (Σ w·n, Σ w·z_eye)
uniform mat4 u_inv_proj;
uniform vec2 u_viewport;

const int kMaxLights = 8;
uniform int u_light_count;
uniform vec3 u_light_to[kMaxLights];  // unit vector towards each light
uniform vec3 u_light_radiance[kMaxLights];
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
uniform vec3 u_background;

uniform bool u_ground;
uniform vec3 u_ground_point;
uniform vec3 u_ground_normal;  // unit
uniform vec3 u_ground_color;
uniform vec3 u_ground_center;
uniform float u_ground_radius;

uniform bool u_shadows;
uniform sampler2DShadow u_shadow_map;
uniform mat4 u_eye_to_shadow;         // eye space → shadow texture (uv, depth)
uniform float u_shadow_texel;         // one shadow texel in uv
uniform float u_shadow_normal_offset;  // eye-space units
uniform float u_shadow_bias;          // shadow-depth units

layout(location = 0) out vec4 o_rgba;

const float kMinWeight = 1e-4;

// 1 = lit, 0 = in shadow; 5×5 taps of hardware 2×2 PCF.
float light0_visibility(vec3 p, vec3 n) {
  if (!u_shadows) return 1.0;
  vec4 s = u_eye_to_shadow * vec4(p + n * u_shadow_normal_offset, 1.0);
  vec3 uvz = s.xyz / s.w;
  // Outside the map nothing casts a shadow; a receiver beyond its far plane (the ground)
  // is behind every caster.
  if (any(lessThan(uvz.xy, vec2(0.0))) || any(greaterThan(uvz.xy, vec2(1.0)))) return 1.0;
  uvz.z = min(uvz.z, 1.0);
  float lit = 0.0;
  for (int y = -2; y <= 2; ++y)
    for (int x = -2; x <= 2; ++x)
      lit += texture(u_shadow_map,
                     vec3(uvz.xy + vec2(x, y) * u_shadow_texel, uvz.z - u_shadow_bias));
  return lit / 25.0;
}

vec3 shade(vec3 p, vec3 n, vec3 albedo, float specular) {
  vec3 to_eye = normalize(-p);
  vec3 result = albedo * u_ambient;
  for (int i = 0; i < u_light_count; ++i) {
    float lambert = dot(n, u_light_to[i]);
    if (lambert <= 0.0) continue;
    float visible = i == 0 ? light0_visibility(p, n) : 1.0;
    vec3 h = normalize(u_light_to[i] + to_eye);
    float spec = specular * pow(max(dot(n, h), 0.0), u_shininess);
    result += u_light_radiance[i] * visible * (albedo * lambert + vec3(spec));
  }
  return result;
}

vec3 linear_to_srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec4 color_sum = texelFetch(u_color_sum, pixel, 0);
  vec4 normal_sum = texelFetch(u_normal_sum, pixel, 0);

  // Eye-space ray through this pixel centre (the eye is at the origin).
  vec2 ndc = gl_FragCoord.xy / u_viewport * 2.0 - 1.0;
  vec4 near_point = u_inv_proj * vec4(ndc, -1.0, 1.0);
  vec3 ray = near_point.xyz / near_point.w;

  float surface_z = -1e30;
  vec3 rgb = u_background;
  if (color_sum.a > kMinWeight) {
    float z = normal_sum.w / color_sum.a;
    vec3 p = ray * (z / ray.z);
    vec3 n = normal_sum.xyz;
    n = dot(n, n) > 0.0 ? normalize(n) : normalize(-p);
    rgb = shade(p, n, color_sum.rgb / color_sum.a, u_specular);
    surface_z = z;
  }

  if (u_ground) {
    float facing = dot(u_ground_normal, ray);
    if (facing < 0.0) {
      vec3 g = ray * (dot(u_ground_normal, u_ground_point) / facing);
      if (g.z > surface_z) {  // the ground is in front of any splat here
        float fade = 1.0 - smoothstep(0.5 * u_ground_radius, u_ground_radius,
                                      distance(g, u_ground_center));
        rgb = mix(u_background, shade(g, u_ground_normal, u_ground_color, 0.0), fade);
      }
    }
  }
  o_rgba = vec4(linear_to_srgb(rgb), 1.0);
}
