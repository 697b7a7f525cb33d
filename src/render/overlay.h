// What the viewer draws over the scene to teach with: marks made from what the core computed (a
// vertex's candidates and ring, the BV tree at a depth, the shell's cells, the next collapses).
// Plain CPU data; the renderer only draws it.
#pragma once

#include <vector>

#include "render/vertex_data.h"

namespace autocage::render {

struct Overlay {
  SurfaceData boxes;   // translucent faces, depth-tested (vertex colours; Overlay::box_opacity)
  LineData box_edges;  // their edges, depth-tested
  LineData lines;      // segments over everything: nothing hides them
  struct Points {
    float size = 6;  // diameter in pixels (times Scene::pixel_scale)
    std::vector<LineVertex> vertices;
  };
  std::vector<Points> points;  // round points over everything, a set per size
  float box_opacity = 0.3f;

  bool empty() const {
    bool none = boxes.vertices.empty() && box_edges.vertices.empty() && lines.vertices.empty();
    for (const Points& p : points) none = none && p.vertices.empty();
    return none;
  }
};

}  // namespace autocage::render
