// Picking works on projected positions because what the user aims at is a place on the screen;
// dragging inverts the projection locally: at the anchor's depth one pixel is
// 2 * depth * tan(fov / 2) / height model units along the camera's right and up vectors.
#include "app/picking.h"

#include <algorithm>
#include <cmath>

namespace autocage::app {

ScreenView ScreenView::of(const render::Camera& camera, float width, float height) {
  ScreenView s;
  s.width = std::max(1.0f, width);
  s.height = std::max(1.0f, height);
  s.view = camera.view();
  s.projection = camera.projection(s.width / s.height);
  return s;
}

bool ScreenView::project(const Vec3& p, glm::vec2& screen) const {
  const glm::vec4 c = projection * view * glm::vec4(glm::vec3(p.x(), p.y(), p.z()), 1.0f);
  if (c.w <= 1e-9f) return false;
  screen = glm::vec2((c.x / c.w + 1) * 0.5f * width, (1 - c.y / c.w) * 0.5f * height);
  return true;
}

int pick_nearest(const ScreenView& view, const std::vector<Vec3>& points, glm::vec2 screen,
                 float radius) {
  int best = -1;
  float best_d2 = radius * radius;
  for (size_t i = 0; i < points.size(); ++i) {
    glm::vec2 s;
    if (!view.project(points[i], s)) continue;
    const glm::vec2 d = s - screen;
    const float d2 = glm::dot(d, d);
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<int> points_in_rect(const ScreenView& view, const std::vector<Vec3>& points,
                                glm::vec2 a, glm::vec2 b) {
  const glm::vec2 lo = glm::min(a, b), hi = glm::max(a, b);
  std::vector<int> inside;
  for (size_t i = 0; i < points.size(); ++i) {
    glm::vec2 s;
    if (view.project(points[i], s) && s.x >= lo.x && s.x <= hi.x && s.y >= lo.y && s.y <= hi.y) {
      inside.push_back(static_cast<int>(i));
    }
  }
  return inside;
}

Vec3 drag_offset(const render::Camera& camera, float viewport_height, const Vec3& anchor, float dx,
                 float dy, int axis) {
  const glm::mat4 view = camera.view();
  const glm::mat4 inverse = glm::inverse(view);
  const glm::vec3 right(inverse[0]), up(inverse[1]);
  const glm::vec4 eye = view * glm::vec4(glm::vec3(anchor.x(), anchor.y(), anchor.z()), 1.0f);
  const float depth = std::max(1e-6f, -eye.z);
  const float per_pixel =
      2 * depth * std::tan(glm::radians(camera.fov_y) / 2) / std::max(1.0f, viewport_height);
  if (axis < 0 || axis > 2) {
    const glm::vec3 w = per_pixel * (dx * right - dy * up);
    return Vec3(w.x, w.y, w.z);
  }
  glm::vec3 a(0.0f);
  a[axis] = 1;
  const float qx = glm::dot(a, right), qy = -glm::dot(a, up);  // the axis on screen, per unit
  const float q2 = qx * qx + qy * qy;
  Vec3 offset = Vec3::Zero();
  if (q2 < 1e-4f) return offset;
  offset[axis] = per_pixel * (dx * qx + dy * qy) / q2;
  return offset;
}

}  // namespace autocage::app
