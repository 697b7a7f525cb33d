#version 330 core
// Lines and points: a position and a per-vertex colour (the BV tree's depth palette; white for
// a mesh's wireframe, which u_color then tints).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_color;

uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_point_size;

out vec3 v_color;

void main() {
  v_color = a_color;
  gl_Position = u_projection * u_view * vec4(a_position, 1.0);
  gl_PointSize = u_point_size;
}
