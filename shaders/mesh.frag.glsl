#version 450 core
// A triangle fragment: the same attribute outputs as a splat of weight 1 (the colour outputs
// are masked off in the depth-only passes; one program draws every pass, so the attribute
// pass meets exactly the depth the visibility pass wrote).

in vec3 v_normal;
in float v_z_eye;
in vec3 v_color;

layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_normal;

void main() {
  float len = length(v_normal);
  o_color = vec4(v_color, 1.0);
  o_normal = vec4(len > 0.0 ? v_normal / len : vec3(0.0), v_z_eye);
}
