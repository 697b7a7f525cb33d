#version 330 core
// Round points: discard the corners of the square gl_PointSize sprite, with a darker rim so
// points stay visible on a surface of their own colour.
in vec3 v_color;

uniform vec4 u_color;

out vec4 frag_color;

void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  float r2 = dot(p, p);
  if (r2 > 1.0) discard;
  float shade = r2 > 0.55 ? 0.55 : 1.0;
  frag_color = vec4(v_color * u_color.rgb * shade, u_color.a);
}
