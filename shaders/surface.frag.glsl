#version 330 core
// Two-sided Blinn-Phong with a headlight (so nothing faces away from all light) and a key light
// from the upper left (so shape reads from shading). Opacity comes in through u_color.a.
in vec3 v_eye_position;
in vec3 v_eye_normal;
in vec3 v_color;

uniform vec4 u_color;     // tint (rgb) and opacity (a)
uniform bool u_lighting;  // off: flat colours

out vec4 frag_color;

const vec3 kKeyDirection = vec3(-0.45, 0.65, 0.61);  // towards the key light, eye space
const float kAmbient = 0.16;
const float kHeadlight = 0.52;
const float kKey = 0.42;
const float kSpecular = 0.22;
const float kShininess = 48.0;

void main() {
  vec3 base = v_color * u_color.rgb;
  if (!u_lighting) {
    frag_color = vec4(base, u_color.a);
    return;
  }
  vec3 n = normalize(v_eye_normal);
  vec3 to_eye = normalize(-v_eye_position);
  // Two-sided: a back face is lit as if its normal pointed at the viewer.
  if (dot(n, to_eye) < 0.0) n = -n;
  vec3 key = normalize(kKeyDirection);

  float diffuse = kHeadlight * max(dot(n, to_eye), 0.0) + kKey * max(dot(n, key), 0.0);
  float specular = pow(max(dot(n, normalize(key + to_eye)), 0.0), kShininess) +
                   0.5 * pow(max(dot(n, to_eye), 0.0), kShininess);
  vec3 lit = base * (kAmbient + diffuse) + vec3(kSpecular * specular);
  frag_color = vec4(min(lit, vec3(1.0)), u_color.a);
}
