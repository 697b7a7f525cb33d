// Figure 1 of Kanaya et al.: a run of the method in six labelled panels, three to a row, drawn
// offscreen into one image. The CLI (`autocage render --figure`) and the viewer's Export panel
// both make it here.
#pragma once

#include <array>
#include <string>

#include "core/pipeline.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/text.h"

namespace autocage::render {

constexpr int kFigurePanels = 6;

/// The paper's caption of panel i: "(a) An original dense model.", ..., "(f) A cage.".
const char* figure_label(int i);
/// The stage panel i shows: model, bv, tree, hull, net, cage.
Stage figure_stage(int i);

/// Where panel i lies in a width x height figure: its picture, and the strip under it that holds
/// its label (pixels from the top left).
struct FigureCell {
  int x = 0, y = 0, width = 0, height = 0;  // the picture
  int label_y = 0, label_height = 0;        // the label strip, as wide as the picture
};
FigureCell figure_cell(int i, int width, int height);

/// Draws panel i's caption into its label strip of `figure`, centred, shrunk to fit its width.
void draw_figure_label(Image& figure, int i, const Font& font);

/// The states the panels show: the last state of each of their stages. Runs the pipeline to the
/// end if it has not been, and leaves its cursor where it was.
std::array<PipelineState, kFigurePanels> figure_states(Pipeline& pipeline);

/// Draws the figure with the current GL context (OSMesa or a window's) through `renderer`, which
/// is left showing the last panel. Every panel has the same camera: `view`'s direction, framed on
/// everything the panels show. Raises OptionError for a size that cannot hold six panels (at
/// least 96 x 64) or is above kMaxImageSize.
Image render_figure(Renderer& renderer, const Mesh& model,
                    const std::array<PipelineState, kFigurePanels>& states, int width, int height,
                    const Camera& view, const Font& font);

}  // namespace autocage::render
