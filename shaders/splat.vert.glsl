#version 450 core
// Splats as quads lying in the splat plane (BHZK05 object-space quads): corner
// c + s·u + t·v with (s, t) ∈ {±1}². Vertex 4i + k is corner k of splat i; the splat's data
// is pulled from storage buffers (an indexed draw of 2 triangles per splat). Used by the
// visibility, attribute and shadow passes for the splats too large on screen or too close to
// the image border to be drawn as points (splat_point.vert.glsl, splat_culling.h).

#include "splat_common.vert.glsl"

out vec2 v_st;                // splat parameters; the ellipse is |st| <= 1
out float v_z_eye;
flat out vec3 v_color;
flat out vec3 v_normal;       // eye space, unit
flat out vec2 v_center_px;    // window coordinates of the centre

void cull() {
  // All corners coincide outside the volume: clipping drops the quad. (Zero-area quads
  // inside it were measured slower: llvmpipe bins them all into one tile.)
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
  v_st = vec2(0.0);
  v_z_eye = 0.0;
  v_color = vec3(0.0);
  v_normal = vec3(0.0);
  v_center_px = vec2(0.0);
  v_clip0 = vec3(0.0);
  v_clip1 = vec3(0.0);
}

void main() {
  int i = 3 * (gl_VertexID >> 2);
  int corner = gl_VertexID & 3;
  vec2 k = vec2(float(corner & 1), float(corner >> 1)) * 2.0 - 1.0;
  vec3 c, u, v, n;
  eye_space_splat(i, c, u, v, n);
  if (back_facing(c, n)) {
    cull();
    return;
  }
  vec2 center_px = to_pixels(u_proj * vec4(c, 1.0));
  vec2 scale = prefilter_stretch(c, u, v, center_px);
  if (outside_frustum(c, max(length(u) * scale.x, length(v) * scale.y))) {
    cull();
    return;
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
  v_normal = n / length(n);
  v_center_px = center_px;
  clip_lines(i, v_clip0, v_clip1);
}
