#version 450 core
// Splats as quads lying in the splat plane (BHZK05 object-space quads): corner
// c + s·u + t·v with (s, t) ∈ {±1}². Vertex 4i + k is corner k of splat i; the splat's data
// is pulled from storage buffers (an indexed draw of 2 triangles per splat). Used by the
// visibility, attribute and shadow passes for the splats too large on screen or too close to
// the image border to be drawn as points (splat_point.vert.glsl, splat_culling.h).

layout(std430, binding = 0) readonly buffer Centers { float centers[]; };
layout(std430, binding = 1) readonly buffer AxesU { float axes_u[]; };
layout(std430, binding = 2) readonly buffer AxesV { float axes_v[]; };
layout(std430, binding = 3) readonly buffer Colors { float colors[]; };

uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;           // orthographic projection (the shadow pass)
uniform vec2 u_viewport;        // pixels
uniform float u_prefilter_px;   // screen-space prefilter radius R_f in pixels
uniform float u_depth_offset;   // visibility pass: push back by this many splat radii
uniform vec4 u_frustum[6];      // eye-space planes, normals pointing inside

out vec2 v_st;                // splat parameters; the ellipse is |st| <= 1
out float v_z_eye;
flat out vec3 v_color;
flat out vec3 v_normal;       // eye space, unit
flat out vec2 v_center_px;    // window coordinates of the centre

const float kMaxInflate = 16.0;  // grazing splats are not stretched without bound

vec2 to_pixels(vec4 clip) { return (clip.xy / max(clip.w, 1e-20) * 0.5 + 0.5) * u_viewport; }

void cull() {
  // All corners coincide outside the volume: clipping drops the quad. (Zero-area quads
  // inside it were measured slower: llvmpipe bins them all into one tile.)
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
  v_st = vec2(0.0);
  v_z_eye = 0.0;
  v_color = vec3(0.0);
  v_normal = vec3(0.0);
  v_center_px = vec2(0.0);
}

void main() {
  int i = 3 * (gl_VertexID >> 2);
  int corner = gl_VertexID & 3;
  vec2 k = vec2(float(corner & 1), float(corner >> 1)) * 2.0 - 1.0;
  vec3 center_world = vec3(centers[i], centers[i + 1], centers[i + 2]);
  vec3 c = (u_view * vec4(center_world, 1.0)).xyz;
  mat3 linear = mat3(u_view);
  vec3 u = linear * vec3(axes_u[i], axes_u[i + 1], axes_u[i + 2]);
  vec3 v = linear * vec3(axes_v[i], axes_v[i + 1], axes_v[i + 2]);
  vec3 n = cross(u, v);
  float n_len = length(n);
  vec3 to_eye = u_ortho ? vec3(0.0, 0.0, 1.0) : -c;
  if (n_len <= 0.0 || dot(n, to_eye) <= 0.0) {
    cull();
    return;
  }

  // Screen-space prefilter: stretch axes that project shorter than ~R_f pixels so the quad
  // covers the prefilter disc; the fragment shader keeps min(r_3d, r_2d).
  vec4 clip_c = u_proj * vec4(c, 1.0);
  vec2 center_px = to_pixels(clip_c);
  float len_u = length(to_pixels(u_proj * vec4(c + u, 1.0)) - center_px);
  float len_v = length(to_pixels(u_proj * vec4(c + v, 1.0)) - center_px);
  float target = 1.5 * u_prefilter_px;
  // Small splats grow as needed; only the stretch of a grazing splat's short axis is capped.
  float cap = max(kMaxInflate, target / max(max(len_u, len_v), 1e-6));
  vec2 scale = vec2(clamp(target / max(len_u, 1e-6), 1.0, cap),
                    clamp(target / max(len_v, 1e-6), 1.0, cap));

  float radius = max(length(u) * scale.x, length(v) * scale.y);
  for (int i = 0; i < 6; ++i) {
    if (dot(u_frustum[i].xyz, c) + u_frustum[i].w < -radius) {
      cull();
      return;
    }
  }

  vec3 p = c + k.x * scale.x * u + k.y * scale.y * v;
  // Visibility pass: push the quad back along the view rays. Scaling about the eye (or a
  // shift along z in orthographic views) keeps its image and its (s, t) mapping exact.
  float eps = u_depth_offset * max(length(u), length(v));
  if (u_ortho) {
    p.z -= eps;
  } else {
    p *= 1.0 + eps / length(c);
  }

  gl_Position = u_proj * vec4(p, 1.0);
  v_st = k * scale;
  v_z_eye = p.z;
  v_color = vec3(colors[i], colors[i + 1], colors[i + 2]);
  v_normal = n / n_len;
  v_center_px = center_px;
}
