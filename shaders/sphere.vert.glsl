#version 450 core
// Ray-cast sphere impostors (phyxel view): a quad facing the eye that just covers the
// sphere's silhouette, one instance per sphere.

layout(location = 0) in vec3 a_center;
layout(location = 1) in float a_radius;
layout(location = 2) in vec3 a_color;

uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;
uniform vec4 u_frustum[6];

out vec3 v_quad_eye;
flat out vec3 v_center;
flat out float v_radius;
flat out vec3 v_color;

void main() {
  vec2 k = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  vec3 c = (u_view * vec4(a_center, 1.0)).xyz;
  float r = a_radius;
  bool culled = r <= 0.0 || (!u_ortho && length(c) <= 1.001 * r);
  for (int i = 0; i < 6; ++i) culled = culled || dot(u_frustum[i].xyz, c) + u_frustum[i].w < -r;
  if (culled) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    v_quad_eye = vec3(0.0);
    v_center = vec3(0.0);
    v_radius = 0.0;
    v_color = vec3(0.0);
    return;
  }
  vec3 right = vec3(1.0, 0.0, 0.0), up = vec3(0.0, 1.0, 0.0);
  float half_size = r;
  if (!u_ortho) {
    // The silhouette cone cuts the plane through c normal to the view ray in a circle of
    // radius r·d/√(d² − r²).
    float d = length(c);
    vec3 dir = c / d;
    vec3 helper = abs(dir.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    right = normalize(cross(dir, helper));
    up = cross(right, dir);
    half_size = r * d / sqrt(d * d - r * r);
  }
  vec3 p = c + (k.x * right + k.y * up) * half_size * 1.01;
  gl_Position = u_proj * vec4(p, 1.0);
  v_quad_eye = p;
  v_center = c;
  v_radius = r;
  v_color = a_color;
}
