// Included by splat_visibility.frag.glsl and splat_attribute.frag.glsl: where a fragment lies
// in its splat. With PBA_POINTS (splat_point.vert.glsl) the splat parameters (s, t) and the
// eye depth come from the pixel offset; otherwise they are interpolated over the quad
// (splat.vert.glsl).

#if PBA_POINTS
flat in vec4 v_inv_jacobian;
flat in vec3 v_depth;
flat in vec2 v_quad;
uniform mat4 u_proj;
#else
in vec2 v_st;
in float v_z_eye;
#endif
flat in vec2 v_center_px;
flat in vec3 v_clip0, v_clip1;

uniform float u_prefilter_px;

// False outside the splat's footprint (or beyond one of its clip lines); else r2 = min(r_3d², r_2d²) (BHZK05's approximation
// of the EWA screen-space prefilter) and the fragment's eye depth.
bool in_footprint(out float r2, out float z_eye) {
  vec2 d = gl_FragCoord.xy - v_center_px;
#if PBA_POINTS
  vec2 st = mat2(v_inv_jacobian.xy, v_inv_jacobian.zw) * d;
  z_eye = v_depth.x + dot(clamp(st, -16.0, 16.0), v_depth.yz);  // edge-on: st is huge
#else
  vec2 st = v_st;
  z_eye = v_z_eye;
#endif
  r2 = min(dot(st, st), dot(d, d) / (u_prefilter_px * u_prefilter_px));
  // Clipped splats (a sharp edge: the other face's plane) end at their clip lines.
  bool outside = r2 > 1.0 || dot(v_clip0.xy, st) > v_clip0.z || dot(v_clip1.xy, st) > v_clip1.z;
#if PBA_POINTS
  outside = outside || any(greaterThan(abs(st), v_quad));  // cut to the quad's footprint
#endif
  return !outside;
}

#if PBA_POINTS
// A point has one depth: write that of the splat plane at this fragment.
void write_point_depth(float z_eye) {
  gl_FragDepth = 0.5 * (u_proj[2][2] * z_eye + u_proj[3][2]) /
                     (u_proj[2][3] * z_eye + u_proj[3][3]) + 0.5;
}
#endif
