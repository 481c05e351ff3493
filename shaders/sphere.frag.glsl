#version 450 core
// Sphere impostor: exact ray–sphere hit, its depth, and the same attribute outputs as a
// splat of weight 1 (the colour outputs are masked off in the depth-only passes).

in vec3 v_quad_eye;
flat in vec3 v_center;
flat in float v_radius;
flat in vec3 v_color;

uniform mat4 u_proj;
uniform bool u_ortho;

layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_normal;

void main() {
  vec3 origin = u_ortho ? vec3(v_quad_eye.xy, 0.0) : vec3(0.0);
  vec3 dir = u_ortho ? vec3(0.0, 0.0, -1.0) : normalize(v_quad_eye);
  vec3 oc = origin - v_center;
  float b = dot(dir, oc);
  float disc = b * b - (dot(oc, oc) - v_radius * v_radius);
  if (disc < 0.0) discard;
  vec3 hit = origin + dir * (-b - sqrt(disc));
  vec4 clip = u_proj * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;
  vec3 n = (hit - v_center) / v_radius;
  o_color = vec4(v_color, 1.0);
  o_normal = vec4(n, hit.z);
}
