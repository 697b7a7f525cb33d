// Screen-space picking and dragging for deform mode, in plain glm (no window, unit-tested).
// Screen coordinates are the 3D view's, in pixels with y down, over the whole viewport.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/mesh.h"
#include "render/camera.h"

namespace autocage::app {

struct ScreenView {
  glm::mat4 view{1.0f}, projection{1.0f};
  float width = 1, height = 1;  // viewport size in the units of the screen coordinates

  static ScreenView of(const render::Camera& camera, float width, float height);
  /// Where p lands on screen; false if it is behind the eye.
  bool project(const Vec3& p, glm::vec2& screen) const;
};

/// The point nearest to `screen` on screen within `radius`, or -1.
int pick_nearest(const ScreenView& view, const std::vector<Vec3>& points, glm::vec2 screen,
                 float radius);

/// Indices of the points whose projection lies in the rectangle spanned by corners a and b.
std::vector<int> points_in_rect(const ScreenView& view, const std::vector<Vec3>& points,
                                glm::vec2 a, glm::vec2 b);

/// The move of a point at `anchor` that follows a mouse offset (dx, dy) in pixels: in the plane
/// through the anchor parallel to the screen (axis -1), or along the x, y or z axis (0, 1, 2),
/// by as much as best matches the offset (zero when that axis points at the eye).
Vec3 drag_offset(const render::Camera& camera, float viewport_height, const Vec3& anchor, float dx,
                 float dy, int axis);

}  // namespace autocage::app
