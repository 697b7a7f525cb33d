// The orbit camera. The eye sits on a sphere around the target: azimuth turns about +y (0 looks
// down -z, 90 looks down -x from the right), elevation lifts it above the horizon. frame() fits
// the box's eight corners, not its bounding sphere, so a model fills most of the view.
#include "render/camera.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <glm/gtc/matrix_transform.hpp>

#include "core/errors.h"

namespace autocage::render {

namespace {

constexpr float kMaxElevation = 89.0f;  // the up vector degenerates at the poles
constexpr float kFarRatio = 1000.0f;    // far plane = distance * kFarRatio
constexpr float kFill = 0.9f;           // frame(): the box spans this much of the tighter side

// Unit vectors of the view: from the target towards the eye, and the screen's right and up.
struct Basis {
  glm::vec3 back, right, up;
};

Basis view_basis(float azimuth, float elevation) {
  const float az = glm::radians(azimuth), el = glm::radians(elevation);
  Basis b;
  b.back = {std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
  b.right = glm::normalize(glm::cross(glm::vec3(0, 1, 0), b.back));
  b.up = glm::cross(b.back, b.right);
  return b;
}

bool parse_angle(const std::string& text, float* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = static_cast<float>(v);
  return true;
}

}  // namespace

glm::vec3 Camera::eye() const { return target + distance * view_basis(azimuth, elevation).back; }

glm::mat4 Camera::view() const {
  return glm::lookAt(eye(), target, view_basis(azimuth, elevation).up);
}

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fov_y), std::max(aspect, 1e-6f), distance * near_ratio,
                          distance * kFarRatio);
}

void Camera::frame(const Aabb& box, float aspect) {
  if (box.empty()) return;
  const Vec3 c = box.center();
  target = glm::vec3(c.x(), c.y(), c.z());
  const Basis b = view_basis(azimuth, elevation);
  const float tan_y = std::tan(glm::radians(fov_y) / 2) * kFill;
  const float tan_x = tan_y * std::max(aspect, 1e-6f);
  const float size = std::max(static_cast<float>(box.diagonal()), 1e-6f);
  // A corner at offset o from the target is in view when its distance in front of the eye,
  // distance - o.back, is at least |o.right| / tan_x and |o.up| / tan_y.
  float needed = 0;
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 corner((i & 1 ? box.max : box.min).x(), (i & 2 ? box.max : box.min).y(),
                           (i & 4 ? box.max : box.min).z());
    const glm::vec3 o = corner - target;
    const float ahead = glm::dot(o, b.back);
    needed = std::max({needed, ahead + std::abs(glm::dot(o, b.right)) / tan_x,
                       ahead + std::abs(glm::dot(o, b.up)) / tan_y,
                       // and in front of the near plane, with room to spare
                       (ahead + 0.05f * size) / (1.0f - near_ratio)});
  }
  distance = needed;
}

void Camera::orbit(float d_azimuth, float d_elevation) {
  azimuth = std::fmod(azimuth + d_azimuth, 360.0f);
  elevation = std::clamp(elevation + d_elevation, -kMaxElevation, kMaxElevation);
}

void Camera::pan(float dx, float dy) {
  // dy = 1 moves the target by half the view's height at the target's depth.
  const Basis b = view_basis(azimuth, elevation);
  const float half_height = distance * std::tan(glm::radians(fov_y) / 2);
  target += (dx * b.right + dy * b.up) * half_height;
}

void Camera::zoom(float factor) {
  if (!(factor > 0) || !std::isfinite(factor)) return;
  distance = std::max(distance * factor, 1e-6f);
}

void Camera::set_view(const std::string& name) {
  struct Named {
    const char* name;
    float azimuth, elevation;
  };
  static const Named kViews[] = {
      {"front", 0, 0},   {"back", 180, 0},  {"side", 90, 0},
      {"right", 90, 0},  {"left", -90, 0},  {"top", 0, kMaxElevation},
      {"bottom", 0, -kMaxElevation},
      {"iso", 45, 35.264f},  // the cube's diagonal points at the eye
  };
  for (const Named& v : kViews) {
    if (name == v.name) {
      azimuth = v.azimuth;
      elevation = v.elevation;
      return;
    }
  }
  const auto comma = name.find(',');
  float az = 0, el = 0;
  if (comma != std::string::npos && parse_angle(name.substr(0, comma), &az) &&
      parse_angle(name.substr(comma + 1), &el) && el >= -90 && el <= 90) {
    azimuth = std::fmod(az, 360.0f);
    elevation = std::clamp(el, -kMaxElevation, kMaxElevation);
    return;
  }
  throw OptionError("unknown view '" + name +
                    "' (views: front, back, side, right, left, top, bottom, iso, or AZIMUTH,ELEVATION "
                    "in degrees with elevation in [-90, 90])");
}

}  // namespace autocage::render
