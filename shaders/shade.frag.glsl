#version 450 core
// Pass 3: normalize the accumulated attributes, then deferred Blinn–Phong for each
// directional light plus ambient, a shadow map from light 0, an analytic ground plane
// (ray cast per pixel, fading into the background), exposure and a filmic shoulder on the
// shaded radiance, and the exact linear → sRGB transfer.
// Everything is in eye space. Compiled per renderer with PBA_LIGHT_COUNT, PBA_SHADOWS and
// PBA_GROUND defined: constant loops and no dead branches are several times faster on
// llvmpipe than uniform-driven ones. The pass is drawn in scissor rectangles
// (render/shading_regions.h) with six variants: the full one where a splat may show and the
// shadow map may be read, PBA_SHADOWS 0 where it cannot be, PBA_SPLATS 0 where only the
// ground can show (with shadows or without), PBA_INNER_GROUND where only the ground's inner
// disc can, and PBA_BACKGROUND_ONLY where neither a splat nor the ground can show (llvmpipe
// would run every branch for every pixel); the last two are one colour (shade.vert.glsl).
#ifndef PBA_LIGHT_COUNT
#define PBA_LIGHT_COUNT 1
#define PBA_SHADOWS 1
#define PBA_GROUND 1
#endif
#ifndef PBA_BACKGROUND_ONLY
#define PBA_BACKGROUND_ONLY 0
#endif
#ifndef PBA_SPLATS
#define PBA_SPLATS 1
#endif
#ifndef PBA_EDGE_AA
#define PBA_EDGE_AA 0
#endif
#ifndef PBA_INNER_GROUND
#define PBA_INNER_GROUND 0
#endif

uniform sampler2D u_color_sum;   // (Σ w·rgb, Σ w)
uniform sampler2D u_normal_sum;  // (Σ w·n, Σ w·z_eye)
uniform mat4 u_inv_proj;
uniform vec2 u_viewport;

uniform vec3 u_ground_point;
uniform vec3 u_ground_center;
uniform float u_ground_radius;

layout(location = 0) out vec4 o_rgba;

const float kMinWeight = 1e-4;
// A neighbour's surface lies in front of this pixel's when nearer by this fraction of its depth.
const float kSeparation = 0.02;

#include "shade_lighting.glsl"

#if PBA_GROUND && !PBA_SPLATS && !PBA_SHADOWS
flat in vec3 v_ground_radiance;  // shade.vert.glsl: the ground's shaded colour
#endif
#if PBA_INNER_GROUND || PBA_BACKGROUND_ONLY
flat in vec3 v_srgb;  // shade.vert.glsl: the output
#endif


// 0.5 + the distance in pixels from the pixel centre in to the outline of the splat surface it
// shows, from 0.5 (on the outline) to 1.5 (a pixel or more inside), so that coverage of this
// pixel is min(·, 1) and that of the pixel beyond an outline 1 px away is · − 1. The normals'
// length carries the blended splats' estimate of it (splat_attribute.frag.glsl); a triangle or
// sphere fragment covers its pixel (1), with nothing beyond.
float edge_coverage(vec4 color_sum, vec4 normal_sum) {
  return length(normal_sum.xyz) / color_sum.a;
}

// What pixel `pixel` shows (a splat surface, the ground, the background), shaded. With
// `splats` false the splats are left out (what lies behind them). `coverage`: how much of the
// pixel the splat surface covers, 1 where the pixel shows no splat; `z`: its eye depth.
vec3 pixel_color(ivec2 pixel, bool splats, out float coverage, out float z) {
  // Eye-space ray through the pixel centre (the eye is at the origin).
  vec2 ndc = (vec2(pixel) + 0.5) / u_viewport * 2.0 - 1.0;
  vec4 near_point = u_inv_proj * vec4(ndc, -1.0, 1.0);
  vec3 ray = near_point.xyz / near_point.w;

  // Pick what this pixel shows, then shade it once.
  bool hit = false;
  vec3 p = vec3(0.0), n = vec3(0.0, 0.0, 1.0), albedo = vec3(0.0);
  float specular = u_specular, fade = 1.0;
  coverage = 1.0;
  z = -1e30;
#if !PBA_SPLATS
  specular = 0.0;  // only the ground can show, which has none: the compiler drops the pow
#endif
#if PBA_SPLATS
  vec4 color_sum = texelFetch(u_color_sum, pixel, 0);
  vec4 normal_sum = texelFetch(u_normal_sum, pixel, 0);
  if (splats && color_sum.a > kMinWeight) {
    z = normal_sum.w / color_sum.a;
    p = ray * (z / ray.z);
    float len = length(normal_sum.xyz);
    n = len > 0.0 ? normal_sum.xyz / len : normalize(-p);
    coverage = min(edge_coverage(color_sum, normal_sum), 1.0);
    albedo = color_sum.rgb / color_sum.a;
    hit = true;
  }
#endif
#if PBA_GROUND
  float facing = dot(u_ground_normal, ray);
  if (facing < 0.0) {
    vec3 g = ray * (dot(u_ground_normal, u_ground_point) / facing);
    if (!hit || g.z > p.z) {  // the ground is in front of any splat here
      fade = 1.0 - smoothstep(0.5 * u_ground_radius, u_ground_radius,
                              distance(g, u_ground_center));
      hit = fade > 0.0;
      p = g;
      n = u_ground_normal;
      albedo = u_ground_color;
      specular = 0.0;
      coverage = 1.0;
      z = g.z;
    }
  }
#endif
#if PBA_GROUND && !PBA_SPLATS && !PBA_SHADOWS
  return hit ? mix(u_background, v_ground_radiance, fade) : u_background;
#else
  return hit ? mix(u_background, filmic(shade(p, n, albedo, specular)), fade) : u_background;
#endif
}

void main() {
#if PBA_INNER_GROUND || PBA_BACKGROUND_ONLY
  o_rgba = vec4(v_srgb, 1.0);
  return;
#endif
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float coverage, z;
  vec3 rgb = pixel_color(pixel, true, coverage, z);
#if PBA_SPLATS && PBA_EDGE_AA
  // Edge anti-aliasing from the four neighbours. At an outline the splat surface covers only
  // part of the pixel: blend it with what lies behind, the farthest neighbour (another
  // surface, or none: the ground or background behind this pixel). Just outside an outline, a
  // nearer neighbour's surface may still cover part of this pixel: blend it in.
  ivec2 farthest = pixel, nearer = pixel;
  float far_z = z, overlap = 0.0;
  const ivec2 step[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
  for (int k = 0; k < 4; ++k) {
    ivec2 q = clamp(pixel + step[k], ivec2(0), ivec2(u_viewport) - 1);
    vec4 color_sum = texelFetch(u_color_sum, q, 0);
    if (color_sum.a <= kMinWeight) {
      far_z = -1e30;
      farthest = q;
      continue;
    }
    vec4 normal_sum = texelFetch(u_normal_sum, q, 0);
    float qz = normal_sum.w / color_sum.a;
    if (qz < far_z) {
      far_z = qz;
      farthest = q;
    }
    float reach = edge_coverage(color_sum, normal_sum) - 1.0;
    if (qz > z - kSeparation * qz && reach > overlap) {
      overlap = reach;
      nearer = q;
    }
  }
  float unused_coverage, unused_z;
  if (coverage < 1.0) {
    // One call (llvmpipe would run both of two): the ground or background behind this pixel,
    // or the farthest neighbour's surface.
    bool empty = far_z < -1e29;
    vec3 back = pixel_color(empty ? pixel : farthest, !empty, unused_coverage, unused_z);
    rgb = mix(back, rgb, coverage);
  }
  if (overlap > 0.0)
    rgb = mix(rgb, pixel_color(nearer, true, unused_coverage, unused_z), min(overlap, 0.5));
#endif
  o_rgba = vec4(linear_to_srgb(rgb), 1.0);
}
