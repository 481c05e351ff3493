// Included by splat.vert.glsl (quads) and splat_point.vert.glsl (points): the splat storage
// buffers, the view uniforms and the per-splat set-up both share.

layout(std430, binding = 0) readonly buffer Centers { float centers[]; };
layout(std430, binding = 1) readonly buffer AxesU { float axes_u[]; };
layout(std430, binding = 2) readonly buffer AxesV { float axes_v[]; };
layout(std430, binding = 3) readonly buffer Colors { float colors[]; };
// Compiled with PBA_CLIPPED 1 for frames with clip lines, 0 without (then no clip varyings:
// llvmpipe sets up and stores every fragment input per point, so fewer are cheaper), and
// PBA_PREFILTER_PX, the screen-space prefilter radius R_f in pixels (a constant: no division
// by a uniform per fragment).
#if PBA_CLIPPED
// Two clip lines (a, b, c) per splat: keep a·s + b·t <= c.
layout(std430, binding = 10) readonly buffer Clips { float clips[]; };
flat out vec3 v_clip0, v_clip1;  // clip lines in (s, t): keep a·s + b·t <= c
#else
vec3 v_clip0, v_clip1;  // (0, 0, 0): nothing to pass on
#endif
const float kPrefilterPx = float(PBA_PREFILTER_PX);

uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;           // orthographic projection (the shadow pass)
uniform vec2 u_viewport;        // pixels
uniform float u_depth_offset;   // visibility pass: push back by this many splat radii
uniform vec4 u_frustum[6];      // eye-space planes, normals pointing inside

const float kMaxInflate = 16.0;  // grazing splats are not stretched without bound

vec2 to_pixels(vec4 clip) { return (clip.xy / max(clip.w, 1e-20) * 0.5 + 0.5) * u_viewport; }

// Splat i in eye space: centre c, axes u and v, normal n = u × v.
void eye_space_splat(int i, out vec3 c, out vec3 u, out vec3 v, out vec3 n) {
  c = (u_view * vec4(centers[i], centers[i + 1], centers[i + 2], 1.0)).xyz;
  mat3 linear = mat3(u_view);
  u = linear * vec3(axes_u[i], axes_u[i + 1], axes_u[i + 2]);
  v = linear * vec3(axes_v[i], axes_v[i + 1], axes_v[i + 2]);
  n = cross(u, v);
}

// The clip lines of splat i (i = 3 × its index); (0, 0, 0) clips nothing.
void clip_lines(int i, out vec3 line0, out vec3 line1) {
#if PBA_CLIPPED
  int k = 2 * i;
  line0 = vec3(clips[k], clips[k + 1], clips[k + 2]);
  line1 = vec3(clips[k + 3], clips[k + 4], clips[k + 5]);
#else
  line0 = vec3(0.0);
  line1 = vec3(0.0);
#endif
}

// True if the splat is degenerate or faces away from the viewer.
bool back_facing(vec3 c, vec3 n) {
  vec3 to_eye = u_ortho ? vec3(0.0, 0.0, 1.0) : -c;
  return length(n) <= 0.0 || dot(n, to_eye) <= 0.0;
}

// True if a sphere of `radius` around c lies outside one of the frustum planes.
bool outside_frustum(vec3 c, float radius) {
  for (int k = 0; k < 6; ++k)
    if (dot(u_frustum[k].xyz, c) + u_frustum[k].w < -radius) return true;
  return false;
}

// Screen-space prefilter: the stretch of the axes that project shorter than ~R_f pixels, so
// the quad covers the prefilter disc (the fragment shaders keep min(r_3d, r_2d)). Small splats
// grow as needed; only the stretch of a grazing splat's short axis is capped.
vec2 prefilter_stretch(vec3 c, vec3 u, vec3 v, vec2 center_px) {
  float len_u = length(to_pixels(u_proj * vec4(c + u, 1.0)) - center_px);
  float len_v = length(to_pixels(u_proj * vec4(c + v, 1.0)) - center_px);
  float target = 1.5 * kPrefilterPx;
  float cap = max(kMaxInflate, target / max(max(len_u, len_v), 1e-6));
  return vec2(clamp(target / max(len_u, 1e-6), 1.0, cap),
              clamp(target / max(len_v, 1e-6), 1.0, cap));
}
