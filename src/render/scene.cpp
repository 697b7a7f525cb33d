#include "render/scene.h"

#include "core/errors.h"

namespace autocage::render {

namespace {
constexpr const char* kLayerNames[kLayerCount] = {"model", "bv",  "tree", "hull",
                                                  "shell", "net", "cage"};
}

const char* layer_name(Layer layer) { return kLayerNames[static_cast<int>(layer)]; }

Layer parse_layer(const std::string& name) {
  for (int i = 0; i < kLayerCount; ++i) {
    if (name == kLayerNames[i]) return static_cast<Layer>(i);
  }
  throw OptionError("unknown layer '" + name +
                    "' (layers: model, bv, tree, hull, shell, net, cage)");
}

Scene Scene::for_stage(Stage stage) {
  Scene s;
  LayerStyle& model = s[Layer::Model];
  model.visible = true;
  model.color = {0.85f, 0.78f, 0.66f};

  LayerStyle& bv = s[Layer::Bv];
  bv.color = {0.95f, 0.75f, 0.2f};
  bv.solid = false;
  bv.wire = true;
  bv.wire_color = bv.color;

  LayerStyle& tree = s[Layer::Tree];  // coloured by depth in the renderer; color tints it
  tree.color = {1.0f, 1.0f, 1.0f};
  tree.opacity = 0.25f;
  tree.wire = true;

  LayerStyle& hull = s[Layer::Hull];
  hull.color = {0.3f, 0.75f, 0.95f};
  hull.opacity = 0.35f;
  hull.wire = true;
  hull.wire_color = {0.15f, 0.45f, 0.7f};

  LayerStyle& shell = s[Layer::Shell];  // the voxel cells' faces: the wire shows the cells
  shell.color = {0.7f, 0.55f, 0.95f};
  shell.opacity = 0.3f;
  shell.wire = true;
  shell.wire_color = {0.42f, 0.3f, 0.65f};

  LayerStyle& net = s[Layer::Net];
  net.color = {0.45f, 0.9f, 0.5f};
  net.opacity = 0.25f;
  net.wire = true;
  net.wire_color = {0.2f, 0.6f, 0.25f};
  net.points = true;

  LayerStyle& cage = s[Layer::Cage];
  cage.color = {0.95f, 0.4f, 0.35f};
  cage.opacity = 0.2f;
  cage.wire = true;
  cage.wire_color = {0.62f, 0.12f, 0.1f};

  switch (stage) {
    case Stage::Model:
      break;
    case Stage::Bv:
      bv.visible = true;
      break;
    case Stage::Tree:
      tree.visible = true;
      break;
    case Stage::Hull:
      hull.visible = true;
      break;
    case Stage::Shell:
      shell.visible = true;
      break;
    case Stage::Net:
      net.visible = true;
      break;
    case Stage::Contract:
    case Stage::Decimate:
    case Stage::Flip:
    case Stage::Settle:
    case Stage::Lower:
    case Stage::Cage:
      cage.visible = true;
      break;
  }
  return s;
}

}  // namespace autocage::render
