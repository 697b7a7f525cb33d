// An orbit camera in plain glm: a target, a distance and two angles. Unit-tested, no GL.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "core/mesh.h"

namespace autocage::render {

struct Camera {
  glm::vec3 target{0.0f};
  float distance = 3.0f;
  float azimuth = 30.0f;    // degrees about +y, 0 looks down -z (front view)
  float elevation = 20.0f;  // degrees above the horizon, clamped to (-89, 89)
  float fov_y = 35.0f;      // degrees
  float near_ratio = 0.01f; // near plane = distance * near_ratio

  glm::vec3 eye() const;
  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;

  /// Target the box's centre and back off until the whole box is in view (its corners span about
  /// 90 % of the tighter side) for this view direction and a viewport of width / height = aspect.
  void frame(const Aabb& box, float aspect = 1.0f);
  void orbit(float d_azimuth, float d_elevation);
  /// Pan by a fraction of the view's height (dx, dy in [-1, 1] screen units): the target moves
  /// right by dx and up by dy half-heights of the view at the target's depth.
  void pan(float dx, float dy);
  void zoom(float factor);  // < 1 moves closer

  /// "front", "back", "side" (= "right"), "left", "top", "bottom", "iso", or "AZIMUTH,ELEVATION"
  /// in degrees. Raises OptionError with the list otherwise.
  void set_view(const std::string& name);
};

}  // namespace autocage::render
