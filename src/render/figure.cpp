// The panels share one camera so that the stages compare at one scale, as in the paper, on a
// white ground with the captions the paper gives them.
#include "render/figure.h"

#include <algorithm>
#include <cstring>

#include "core/errors.h"

namespace autocage::render {

namespace {

constexpr const char* kLabels[kFigurePanels] = {"(a) An original dense model.",
                                                "(b) A bounding volume.",
                                                "(c) A bounding volume tree.",
                                                "(d) A convex hull.",
                                                "(e) A triangular net with elastic force.",
                                                "(f) A cage."};
constexpr Stage kStages[kFigurePanels] = {Stage::Model, Stage::Bv,  Stage::Tree,
                                          Stage::Hull,  Stage::Net, Stage::Cage};
const glm::vec3 kPaper(1.0f), kInk(0.0f);

// What the panels show, together: the camera frames it.
Aabb figure_bounds(const Mesh& model, const std::array<PipelineState, kFigurePanels>& states) {
  Aabb box = bounding_box(model.V);
  for (const PipelineState& s : states) {
    if (s.stage >= Stage::Bv) {
      for (const Vec3& c : s.bv.corners()) box.extend(c);
    }
    for (const auto& mesh : {s.hull, s.net, s.cage}) {
      if (mesh && !mesh->V.empty()) box.extend(bounding_box(mesh->V));
    }
  }
  return box;
}

}  // namespace

const char* figure_label(int i) { return kLabels[std::clamp(i, 0, kFigurePanels - 1)]; }
Stage figure_stage(int i) { return kStages[std::clamp(i, 0, kFigurePanels - 1)]; }

FigureCell figure_cell(int i, int width, int height) {
  const int column = i % 3, row = i / 3;
  FigureCell c;
  c.x = width * column / 3;
  c.width = width * (column + 1) / 3 - c.x;
  const int top = height * row / 2, bottom = height * (row + 1) / 2;
  c.label_height = std::max(12, (bottom - top) / 10);
  c.y = top;
  c.height = bottom - top - c.label_height;
  c.label_y = top + c.height;
  return c;
}

void draw_figure_label(Image& figure, int i, const Font& font) {
  const FigureCell c = figure_cell(i, figure.width, figure.height);
  float size = 0.55f * c.label_height;
  const int room = c.width - c.label_height / 2;
  const int w = font.width(kLabels[i], size);
  if (w > room) size *= static_cast<float>(room) / w;
  const int x = c.x + (c.width - font.width(kLabels[i], size)) / 2;
  const int baseline = c.label_y + static_cast<int>(0.5f * c.label_height + 0.35f * size);
  font.draw(figure, x, baseline, kLabels[i], size, kInk);
}

std::array<PipelineState, kFigurePanels> figure_states(Pipeline& pipeline) {
  const size_t cursor = pipeline.cursor();
  while (!pipeline.done()) pipeline.step();
  std::array<PipelineState, kFigurePanels> states;
  for (int i = 0; i < kFigurePanels; ++i) {
    size_t last = 0;
    for (size_t k = 0; k < pipeline.history_size(); ++k) {
      if (pipeline.history(k).stage == kStages[i]) last = k;
    }
    states[i] = pipeline.history(last);
  }
  pipeline.seek(cursor);
  return states;
}

Image render_figure(Renderer& renderer, const Mesh& model,
                    const std::array<PipelineState, kFigurePanels>& states, int width, int height,
                    const Camera& view, const Font& font) {
  if (width < 96 || height < 64 || width > kMaxImageSize || height > kMaxImageSize) {
    throw OptionError("figure size " + std::to_string(width) + "x" + std::to_string(height) +
                      " is out of range (96x64 to " + std::to_string(kMaxImageSize) + " a side)");
  }
  Image figure;
  figure.width = width;
  figure.height = height;
  figure.rgba.assign(static_cast<size_t>(width) * height * 4, 255);
  renderer.set_model(model);
  const FigureCell first = figure_cell(0, width, height);
  Camera camera = view;
  camera.frame(figure_bounds(model, states), static_cast<float>(first.width) / first.height);
  for (int i = 0; i < kFigurePanels; ++i) {
    const FigureCell c = figure_cell(i, width, height);
    Scene scene = Scene::for_stage(kStages[i]);
    scene.background = kPaper;
    scene.pixel_scale = std::max(1.0f, c.height / 500.0f);
    renderer.set_state(states[i]);
    const Image panel = renderer.render_image(scene, camera, c.width, c.height);
    for (int y = 0; y < c.height; ++y) {
      std::memcpy(&figure.rgba[(static_cast<size_t>(c.y + y) * width + c.x) * 4],
                  &panel.rgba[static_cast<size_t>(y) * c.width * 4],
                  static_cast<size_t>(c.width) * 4);
    }
    draw_figure_label(figure, i, font);
  }
  return figure;
}

}  // namespace autocage::render
