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
// PBA_CLIPPED and PBA_PREFILTER_PX as in splat_common.vert.glsl.
#if PBA_CLIPPED
flat in vec3 v_clip0, v_clip1;
#else
const vec3 v_clip0 = vec3(0.0), v_clip1 = vec3(0.0);  // clip nothing
#endif
const float kPrefilterPx = float(PBA_PREFILTER_PX);

// The fragment's splat parameters (s, t) and eye depth.
vec2 footprint_st(out float z_eye) {
#if PBA_POINTS
  vec2 st = mat2(v_inv_jacobian.xy, v_inv_jacobian.zw) * (gl_FragCoord.xy - v_center_px);
  z_eye = v_depth.x + dot(clamp(st, -16.0, 16.0), v_depth.yz);  // edge-on: st is huge
#else
  vec2 st = v_st;
  z_eye = v_z_eye;
#endif
  return st;
}

// False outside the splat's footprint (or beyond one of its clip lines); else
// r2 = min(r_3d², r_2d²) (BHZK05's approximation of the EWA screen-space prefilter).
bool in_footprint(vec2 st, out float r2) {
  vec2 d = gl_FragCoord.xy - v_center_px;
  r2 = min(dot(st, st), dot(d, d) / (kPrefilterPx * kPrefilterPx));
  // Clipped splats (a sharp edge: the other face's plane) end at their clip lines.
  bool outside = r2 > 1.0 || dot(v_clip0.xy, st) > v_clip0.z || dot(v_clip1.xy, st) > v_clip1.z;
#if PBA_POINTS
  outside = outside || any(greaterThan(abs(st), v_quad));  // cut to the quad's footprint
#endif
  return !outside;
}

// Distance in pixels from the fragment's centre to the clip line (a, b, c) (0, 0, 0: none),
// positive inside; j holds d(s, t)/dx and d(s, t)/dy.
float clip_distance_px(vec3 line, vec2 st, mat2 j) {
  float slope = length(vec2(dot(line.xy, j[0]), dot(line.xy, j[1])));
  return slope > 0.0 ? (line.z - dot(line.xy, st)) / slope : 1e9;
}

// 0.5 + the distance in pixels from the pixel centre to the nearest point of the footprint's
// boundary (the ellipse, the prefilter disc where that reaches farther, the clip lines), up to
// 1.5: how much of this pixel (min(·, 1)) and of the next one out (· − 1) the splat would cover
// if its boundary were a straight edge there. j holds d(s, t)/dx and d(s, t)/dy. The prefilter
// disc is a filter, not coverage: a splat seen edge-on is thinner than it, so it counts half
// (measured: the sphere's outline gains 0.5 dB, a beam's grazing top face is a fainter line;
// at 0 the demo's landing loses 0.2 dB).
float pixel_coverage(vec2 st, mat2 j) {
  float r = length(st);
  float slope = length(vec2(dot(st, j[0]), dot(st, j[1]))) / max(r, 1e-6);
  float inside_px = max((1.0 - r) / max(slope, 1e-6),
                        0.5 * (kPrefilterPx - length(gl_FragCoord.xy - v_center_px)));
  inside_px = min(inside_px,
                  min(clip_distance_px(v_clip0, st, j), clip_distance_px(v_clip1, st, j)));
  return clamp(0.5 + inside_px, 0.0, 1.5);
}

#if PBA_POINTS
// A point has one depth: write that of the splat plane at this fragment.
void write_point_depth(float z_eye) {
  gl_FragDepth = 0.5 * (u_proj[2][2] * z_eye + u_proj[3][2]) /
                     (u_proj[2][3] * z_eye + u_proj[3][3]) + 0.5;
}
#endif
