#version 450 core
// Ray-cast sphere impostors (phyxel view): a quad facing the eye that just covers the
// sphere's silhouette; vertex 4i + k is corner k of sphere i (data pulled as for splats).

layout(std430, binding = 4) readonly buffer SphereCenters { float sphere_centers[]; };
layout(std430, binding = 5) readonly buffer SphereRadii { float sphere_radii[]; };
layout(std430, binding = 6) readonly buffer SphereColors { float sphere_colors[]; };

uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;
uniform vec4 u_frustum[6];

out vec3 v_quad_eye;
flat out vec3 v_center;
flat out float v_radius;
flat out vec3 v_color;

void main() {
  int index = gl_VertexID >> 2;
  int i = 3 * index;
  int corner = gl_VertexID & 3;
  vec2 k = vec2(float(corner & 1), float(corner >> 1)) * 2.0 - 1.0;
  vec3 c = (u_view * vec4(sphere_centers[i], sphere_centers[i + 1], sphere_centers[i + 2], 1.0)).xyz;
  float r = sphere_radii[index];
  bool culled = r <= 0.0 || (!u_ortho && length(c) <= 1.001 * r);
  for (int i = 0; i < 6; ++i) culled = culled || dot(u_frustum[i].xyz, c) + u_frustum[i].w < -r;
  if (culled) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // dropped by clipping, see splat.vert.glsl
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
  v_color = vec3(sphere_colors[i], sphere_colors[i + 1], sphere_colors[i + 2]);
}
