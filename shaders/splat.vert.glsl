#version 450 core
// Splats as instanced quads lying in the splat plane (BHZK05 object-space quads): corner
// c + s·u + t·v with (s, t) ∈ {±1}², one instance per splat. Used by the visibility,
// attribute and shadow passes.

layout(location = 0) in vec3 a_center;
layout(location = 1) in vec3 a_axis_u;
layout(location = 2) in vec3 a_axis_v;
layout(location = 3) in vec3 a_color;

uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;           // orthographic projection (the shadow pass)
uniform vec2 u_viewport;        // pixels
uniform float u_prefilter_px;   // screen-space prefilter radius R_f in pixels
uniform float u_depth_offset;   // visibility pass: push back by this many splat radii
uniform bool u_cull_backfaces;
uniform vec4 u_frustum[6];      // eye-space planes, normals pointing inside

out vec2 v_st;                // splat parameters; the ellipse is |st| <= 1
out float v_z_eye;
flat out vec3 v_color;
flat out vec3 v_normal;       // eye space, unit
flat out vec2 v_center_px;    // window coordinates of the centre

const float kMaxInflate = 16.0;  // grazing splats are not stretched without bound

vec2 to_pixels(vec4 clip) { return (clip.xy / max(clip.w, 1e-20) * 0.5 + 0.5) * u_viewport; }

void cull() {
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // all four corners coincide outside the volume
  v_st = vec2(0.0);
  v_z_eye = 0.0;
  v_color = vec3(0.0);
  v_normal = vec3(0.0);
  v_center_px = vec2(0.0);
}

void main() {
  vec2 k = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  vec3 c = (u_view * vec4(a_center, 1.0)).xyz;
  mat3 linear = mat3(u_view);
  vec3 u = linear * a_axis_u;
  vec3 v = linear * a_axis_v;
  vec3 n = cross(u, v);
  float n_len = length(n);
  vec3 to_eye = u_ortho ? vec3(0.0, 0.0, 1.0) : -c;
  if (n_len <= 0.0 || (u_cull_backfaces && dot(n, to_eye) <= 0.0)) {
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
  v_color = a_color;
  v_normal = n / n_len;
  v_center_px = center_px;
}
