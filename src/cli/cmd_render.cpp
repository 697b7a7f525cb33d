// autocage render: a stage of the pipeline, a given cage over its model, or the paper's Figure 1
// of the run, drawn offscreen (OSMesa, no display needed) into a PNG.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/options.h"
#include "core/pipeline.h"
#include "core/report.h"
#include "render/figure.h"
#include "render/renderer.h"
#include "render/text.h"

namespace autocage::cli {

namespace {

constexpr int kMinSize = 16, kMaxSize = 8192;

void print_help() {
  std::printf(
      "usage: autocage render MODEL -o OUT.png [options]\n\n"
      "Runs the pipeline on MODEL up to a stage and renders that stage's layers offscreen (no\n"
      "display needed), or renders a given cage over the model.\n\n"
      "  -o, --output FILE   the image (.png), written atomically\n"
      "  --stage STAGE       model, bv, tree, hull, shell, net, contract, decimate, flip,\n"
      "                      settle or cage: the last state of that stage (default: cage;\n"
      "                      with --cage: model, so the pipeline does not run); shell and\n"
      "                      decimate, flip, settle need a face budget (--faces N)\n"
      "  --cage CAGE         a cage file (.obj, .off, .stl, .ply, .gltf, .glb) to show over the\n"
      "                      model instead of the pipeline's\n"
      "  --show LAYERS       comma list of the layers to show, replacing the stage's default\n"
      "                      (layers: model, bv, tree, hull, shell, net, cage)\n"
      "  --figure            the paper's Figure 1 of the run instead: six labelled panels,\n"
      "                      (a) model, (b) BV, (c) BV tree, (d) convex hull, (e) triangular\n"
      "                      net, (f) cage, three to a row (default size 1800x1200; not with\n"
      "                      --stage, --cage or --show)\n"
      "  --size WxH          image size in pixels, each side %d to %d (default 800x600)\n"
      "  --view VIEW         front, back, side (= right), left, top, bottom, iso, or\n"
      "                      AZIMUTH,ELEVATION in degrees (default 30,20)\n"
      "  --params FILE.json  pipeline parameters as a JSON object; flags override it\n\n"
      "pipeline options (as for 'autocage generate'):\n",
      kMinSize, kMaxSize);
  print_pipeline_options();
}

struct Size {
  int width = 800, height = 600;
};

constexpr Size kFigureSize{1800, 1200};

Size parse_size(const std::string& text) {
  const auto x = text.find_first_of("xX");
  const std::string allowed =
      "WIDTHxHEIGHT, each " + std::to_string(kMinSize) + " to " + std::to_string(kMaxSize);
  if (x == std::string::npos) {
    throw OptionError("--size: '" + text + "' is not a size (allowed: " + allowed + ")");
  }
  Size s;
  s.width = parse_whole("--size width", text.substr(0, x), kMinSize, kMaxSize);
  s.height = parse_whole("--size height", text.substr(x + 1), kMinSize, kMaxSize);
  return s;
}

Stage parse_render_stage(const std::string& text) {
  try {
    return parse_stage(text);
  } catch (const OptionError&) {
    throw OptionError("--stage: unknown stage '" + text + "' (stages: " + stage_names() + ")");
  }
}

std::vector<render::Layer> parse_layers(const std::string& text) {
  std::vector<render::Layer> layers;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    if (item.empty()) continue;
    try {
      layers.push_back(render::parse_layer(item));
    } catch (const OptionError& e) {
      throw OptionError(std::string("--show: ") + e.what());
    }
  }
  if (layers.empty()) {
    throw OptionError("--show: no layers given (layers: model, bv, tree, hull, shell, net, cage)");
  }
  return layers;
}

bool ends_with_png(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png";
}

// The box around what the scene shows, so framing neither clips a cage nor shrinks the model.
Aabb visible_bounds(const render::Scene& scene, const Mesh& model, const PipelineState& state,
                    const Mesh* cage) {
  using render::Layer;
  Aabb box;
  auto add = [&](const Mesh* m) {
    if (m && !m->V.empty()) box.extend(bounding_box(m->V));
  };
  if (scene[Layer::Model].visible) add(&model);
  if ((scene[Layer::Bv].visible || scene[Layer::Tree].visible) && state.stage >= Stage::Bv) {
    for (const Vec3& c : state.bv.corners()) box.extend(c);
  }
  if (scene[Layer::Hull].visible) add(state.hull.get());
  if (scene[Layer::Shell].visible) add(state.shell.get());
  if (scene[Layer::Net].visible) add(state.net.get());
  if (scene[Layer::Cage].visible) add(cage ? cage : state.cage.get());
  if (box.empty()) box.extend(bounding_box(model.V));
  return box;
}

// The pipeline of the model file; the pipeline's refusal of the model names the file.
Pipeline open_pipeline(const std::string& model_path, const PipelineOptions& options) {
  try {
    return Pipeline(read_mesh(model_path), options);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(model_path, e.what());
  }
}

int render_figure_command(const std::string& model_path, const std::string& output,
                          const Size& size, const render::Camera& view,
                          const PipelineOptions& options) {
  if (size.width < 96 || size.height < 64) {
    throw OptionError("--size: a figure needs at least 96x64 pixels");
  }
  const render::Font font(render::Font::default_path());
  Pipeline pipeline = open_pipeline(model_path, options);
  say_what_was_ignored(pipeline.preparation());
  const auto states = render::figure_states(pipeline);
  for (const StageRecord& r : stage_records(pipeline, pipeline.history_size() - 1)) {
    std::fprintf(stderr, "%s (%.3f s)\n", r.summary.c_str(), r.seconds);
  }
  // The panels are drawn in tiles of their own size: the context only needs to hold one.
  const render::FigureCell cell = render::figure_cell(0, size.width, size.height);
  render::HeadlessContext context(cell.width + 1, cell.height + 1);
  render::Renderer renderer;
  const render::Image figure = render::render_figure(renderer, pipeline.model(), states, size.width,
                                                     size.height, view, font);
  render::write_png(output, figure);
  std::fprintf(stderr, "wrote %s: %dx%d, Figure 1 of the run\n", output.c_str(), size.width,
               size.height);
  return 0;
}

}  // namespace

int cmd_render(const Argv& argv) {
  if (wants_help(argv)) {
    print_help();
    return 0;
  }
  std::set<std::string> valued = {"-o",     "--output", "--stage", "--cage",
                                  "--show", "--size",   "--view"},
                        toggles;
  add_pipeline_options(valued, toggles);
  const Args args(argv, valued, {"--figure"}, toggles);
  args.expect_positionals(1, 1, "one MODEL");
  const std::string model_path = args.positionals()[0];
  const auto output = args.get("-o") ? args.get("-o") : args.get("--output");
  if (!output) throw OptionError("render: -o OUT.png is required");
  if (!ends_with_png(*output))
    throw OptionError("render: " + *output + ": the output must be .png");

  // Every option is checked before the (possibly long) pipeline runs.
  const bool figure = args.has("--figure");
  if (figure) {
    for (const char* other : {"--stage", "--cage", "--show"}) {
      if (args.has(other)) {
        throw OptionError(std::string("render: --figure shows every stage: not with ") + other);
      }
    }
  }
  const auto cage_path = args.get("--cage");
  const Stage stage = parse_render_stage(args.get_or("--stage", cage_path ? "model" : "cage"));
  const Size size =
      args.get("--size") ? parse_size(*args.get("--size")) : (figure ? kFigureSize : Size());
  render::Camera camera;
  try {
    camera.set_view(args.get_or("--view", "30,20"));
  } catch (const OptionError& e) {
    throw OptionError(std::string("--view: ") + e.what());
  }
  render::Scene scene = render::Scene::for_stage(stage);
  if (cage_path) scene[render::Layer::Cage].visible = true;
  if (auto show = args.get("--show")) {
    for (auto& layer : scene.layers) layer.visible = false;
    for (render::Layer l : parse_layers(*show)) scene[l].visible = true;
  }
  // Lines and points keep their look at any size: one pixel wide at 600 rows.
  const float scale = std::max(1.0f, size.height / 600.0f);
  scene.line_width *= scale;
  for (auto& layer : scene.layers) layer.point_size *= scale;

  const PipelineOptions options = pipeline_options(args);
  if (figure) return render_figure_command(model_path, *output, size, camera, options);
  const std::vector<Stage> path = stage_path(options);
  if (std::find(path.begin(), path.end(), stage) == path.end()) {
    throw OptionError(std::string("--stage: this run has no ") + stage_name(stage) +
                      " stage (its stages: " + stage_names(path) + ")");
  }

  Pipeline pipeline = open_pipeline(model_path, options);
  say_what_was_ignored(pipeline.preparation());
  Mesh cage;  // in the pipeline's frame, as the model and the states are drawn
  if (cage_path) cage = pipeline.preparation().frame.to_frame(read_mesh(*cage_path));
  // The last state of the stage: run into the next one, then step back.
  pipeline.run_to(stage);
  while (!pipeline.done() && pipeline.state().stage == stage) pipeline.step();
  if (pipeline.state().stage != stage) pipeline.back();
  for (const StageRecord& r : stage_records(pipeline, pipeline.cursor())) {
    std::fprintf(stderr, "%s (%.3f s)\n", r.summary.c_str(), r.seconds);
  }
  const PipelineState& state = pipeline.state();

  render::HeadlessContext context(size.width, size.height);
  render::Renderer renderer;
  renderer.set_model(pipeline.model());
  renderer.set_state(state);
  if (cage_path) renderer.set_cage_override(&cage);
  camera.frame(visible_bounds(scene, pipeline.model(), state, cage_path ? &cage : nullptr),
               static_cast<float>(size.width) / size.height);
  renderer.draw(scene, camera, size.width, size.height);
  render::write_png(*output, renderer.read_pixels(size.width, size.height));
  std::fprintf(stderr, "wrote %s: %dx%d, stage %s\n", output->c_str(), size.width, size.height,
               stage_name(stage));
  return 0;
}

}  // namespace autocage::cli
