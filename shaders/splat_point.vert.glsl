#version 450 core
// Small splats as points, one vertex per splat (splat_culling.h picks them). The splat's
// image is approximated by the affine map of its plane at the centre (the local Jacobian J of
// the projection, as in Zwicker et al.'s EWA splatting): the fragment shader gets (s, t) back
// from the pixel offset with J⁻¹, and the eye depth from (s, t). The point is the square
// around the ellipse and the prefilter disc. Used by the visibility, attribute and shadow
// passes, with the fragment shaders compiled with PBA_POINTS.

#include "splat_common.vert.glsl"

flat out vec3 v_color;
flat out vec3 v_normal;         // eye space, unit
flat out vec2 v_center_px;      // window coordinates of the centre
flat out vec4 v_inv_jacobian;   // (s, t) = mat2(v_inv_jacobian) · (pixel − centre)
flat out vec3 v_depth;          // eye z = v_depth.x + dot((s, t), v_depth.yz), pushed back
flat out vec2 v_quad;           // |s| ≤ v_quad.x, |t| ≤ v_quad.y: the quad splat.vert.glsl draws

void cull() {
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the volume: clipping drops the point
  gl_PointSize = 1.0;
  v_color = vec3(0.0);
  v_normal = vec3(0.0);
  v_center_px = vec2(0.0);
  v_clip0 = vec3(0.0);
  v_clip1 = vec3(0.0);
  v_inv_jacobian = vec4(0.0);
  v_depth = vec3(0.0);
  v_quad = vec2(0.0);
}

void main() {
  int i = 3 * gl_VertexID;
  vec3 c, u, v, n;
  eye_space_splat(i, c, u, v, n);
  float radius = max(length(u), length(v));
  if (back_facing(c, n) || outside_frustum(c, radius)) {
    cull();
    return;
  }

  // Pixel offsets per unit s and t: d/ds of the window position of c + s·u + t·v at s = t = 0.
  vec4 clip = u_proj * vec4(c, 1.0);
  vec4 clip_u = u_proj * vec4(u, 0.0);
  vec4 clip_v = u_proj * vec4(v, 0.0);
  vec2 half_viewport = 0.5 * u_viewport;
  vec2 ndc = clip.xy / clip.w;
  mat2 jacobian = mat2(half_viewport * (clip_u.xy - ndc * clip_u.w) / clip.w,
                       half_viewport * (clip_v.xy - ndc * clip_v.w) / clip.w);
  float det = determinant(jacobian);
  // A splat seen exactly edge-on has no inverse: its (s, t) are then far outside the ellipse
  // and only the prefilter disc remains, as for its quad.
  mat2 inverse_jacobian = abs(det) > 1e-12 ? inverse(jacobian) : mat2(1e12);
  // Half extents of the ellipse J·{|st| ≤ 1}: the lengths of J's rows.
  vec2 extent = vec2(length(vec2(jacobian[0][0], jacobian[1][0])),
                     length(vec2(jacobian[0][1], jacobian[1][1])));
  float half_size = max(max(extent.x, extent.y), kPrefilterPx);

  // The footprint is cut to the quad splat.vert.glsl would draw (its prefilter stretch, capped
  // for grazing splats), so both shapes cover the same pixels.
  vec2 center_px = to_pixels(clip);
  vec2 quad = prefilter_stretch(c, u, v, center_px);

  // Visibility pass: the same push-back along the view rays as splat.vert.glsl.
  float push = 1.0 + u_depth_offset * radius / length(c);
  vec3 depth = vec3(c.z, u.z, v.z) * push;
  if (u_ortho) depth = vec3(c.z - u_depth_offset * radius, u.z, v.z);

  gl_Position = clip;
  gl_PointSize = 2.0 * half_size + 0.05;  // llvmpipe snaps the square to 1/256 px
  v_color = vec3(colors[i], colors[i + 1], colors[i + 2]);
  v_normal = n / length(n);
  v_center_px = center_px;
  clip_lines(i, v_clip0, v_clip1);
  v_inv_jacobian = vec4(inverse_jacobian[0], inverse_jacobian[1]);
  v_depth = depth;
  v_quad = quad;
}
