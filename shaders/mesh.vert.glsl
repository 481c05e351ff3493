#version 450 core
// Triangles (the mesh reference of the picture-quality measurement): vertex k of the draw is
// vertex k of the triangle soup, pulled from storage buffers 7–9 as the splats are from 0–3.

layout(std430, binding = 7) readonly buffer MeshVertices { float mesh_vertices[]; };
layout(std430, binding = 8) readonly buffer MeshNormals { float mesh_normals[]; };
layout(std430, binding = 9) readonly buffer MeshColors { float mesh_colors[]; };

uniform mat4 u_view;
uniform mat4 u_proj;

out vec3 v_normal;  // eye space
out float v_z_eye;
out vec3 v_color;

void main() {
  int i = 3 * gl_VertexID;
  vec4 p = u_view * vec4(mesh_vertices[i], mesh_vertices[i + 1], mesh_vertices[i + 2], 1.0);
  v_normal = mat3(u_view) * vec3(mesh_normals[i], mesh_normals[i + 1], mesh_normals[i + 2]);
  v_z_eye = p.z;
  v_color = vec3(mesh_colors[i], mesh_colors[i + 1], mesh_colors[i + 2]);
  gl_Position = u_proj * p;
}
