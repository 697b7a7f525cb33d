// What to draw and how: one description filled in by the viewer's panels and by the CLI alike.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <string>

#include "core/pipeline.h"

namespace autocage::render {

enum class Layer { Model, Bv, Tree, Hull, Shell, Net, Cage };
constexpr int kLayerCount = 7;
const char* layer_name(Layer layer);
/// "model", "bv", "tree", "hull", "shell", "net", "cage"; raises OptionError otherwise.
Layer parse_layer(const std::string& name);

struct LayerStyle {
  bool visible = false;
  glm::vec3 color{0.8f};
  float opacity = 1.0f;  // < 1: translucent (drawn after the opaque layers, no depth writes)
  bool solid = true;     // filled triangles (boxes: their faces)
  bool wire = false;     // edges on top
  glm::vec3 wire_color{0.1f};
  bool points = false;  // vertices as points (the net's)
  float point_size = 4.0f;
};

struct Scene {
  std::array<LayerStyle, kLayerCount> layers;  // indexed by Layer
  glm::vec3 background{0.16f, 0.17f, 0.20f};
  bool lighting = true;  // headlight + key light; off: flat colours
  float line_width = 1.0f;
  bool msaa = true;  // 4x multisampling
  // Line widths and point sizes (the layers' and the overlay's) are multiplied by it: an image
  // larger than the window keeps their look.
  float pixel_scale = 1.0f;

  LayerStyle& operator[](Layer l) { return layers[static_cast<int>(l)]; }
  const LayerStyle& operator[](Layer l) const { return layers[static_cast<int>(l)]; }

  /// The default look with the layers that teach `stage` shown (model always; the BV at bv, the
  /// leaves coloured by depth at tree, the hull at hull, the voxel shell at shell, the net with its
  /// points at net, the translucent wireframed cage from contract on).
  static Scene for_stage(Stage stage);
};

}  // namespace autocage::render
