#version 330 core
// Lit surfaces: positions and normals go to eye space, where the lights are fixed.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;

uniform mat4 u_view;
uniform mat4 u_projection;

out vec3 v_eye_position;
out vec3 v_eye_normal;
out vec3 v_color;

void main() {
  vec4 eye = u_view * vec4(a_position, 1.0);
  v_eye_position = eye.xyz;
  // The view matrix is a rotation plus a translation, so it maps normals as it maps directions.
  v_eye_normal = mat3(u_view) * a_normal;
  v_color = a_color;
  gl_Position = u_projection * eye;
}
