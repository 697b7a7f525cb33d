// autocage deform: moves a model with its cage. Binds the model's vertices to CAGE (mean value or
// Green coordinates), applies DEFORMED_CAGE and writes the model with its faces and vertex order.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/coordinates.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/prepare_model.h"

namespace autocage::cli {

namespace {

void print_help() {
  std::printf(
      "usage: autocage deform MODEL CAGE DEFORMED_CAGE -o OUT [options]\n\n"
      "Moves MODEL with its cage: binds the model's vertices to CAGE, then writes the model as\n"
      "DEFORMED_CAGE carries it (same faces and vertex order as MODEL). DEFORMED_CAGE must be "
      "CAGE\n"
      "with moved vertices: same vertex count, same face list in the same order. CAGE must be\n"
      "closed and outward-oriented, with the model inside it. Progress goes to stderr.\n\n"
      "  -o, --output FILE       the deformed model (.obj, .off, .ply, .gltf or .glb), written\n"
      "                          atomically\n"
      "  --coords mvc|green      mean value coordinates (default; reproduce any affine map of the\n"
      "                          cage) or Green coordinates (reproduce similarities, preserve\n"
      "                          shape better under large deformations)\n"
      "  --save-weights FILE     save the binding (weights and rest cage) to a binary file\n"
      "  --load-weights FILE     reuse a saved binding instead of binding again; it must have "
      "been\n"
      "                          made for MODEL's vertex count and for CAGE, and with --coords if\n"
      "                          that is given\n\n"
      "Inputs: OBJ, OFF, STL, PLY or glTF (.gltf, .glb). Exit codes: 0 success, 1 failure, 2 bad\n"
      "input or usage.\n");
}

CoordinateType parse_coords(const std::string& text) {
  if (text == "mvc") return CoordinateType::MeanValue;
  if (text == "green") return CoordinateType::Green;
  throw OptionError("--coords: expected mvc or green, got '" + text + "'");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A saved binding may only be reused for the cage and model it was made for.
void check_binding_matches(const CageBinding& b, const std::string& weights_path, const Mesh& model,
                           const std::string& model_path, const Mesh& cage,
                           const std::string& cage_path) {
  if (b.num_points() != static_cast<int>(model.V.size())) {
    throw InputError(weights_path, "binds " + std::to_string(b.num_points()) + " points but " +
                                       model_path + " has " + std::to_string(model.V.size()) +
                                       " vertices");
  }
  bool same = b.cage.F == cage.F && b.cage.V.size() == cage.V.size();
  const double tol = 1e-9 * bounding_box(cage.V).diagonal();
  for (size_t i = 0; same && i < cage.V.size(); ++i) same = (b.cage.V[i] - cage.V[i]).norm() <= tol;
  if (!same) throw InputError(weights_path, "was bound to a different cage than " + cage_path);
}

}  // namespace

int cmd_deform(const Argv& argv) {
  if (wants_help(argv)) {
    print_help();
    return 0;
  }
  const Args args(argv, {"-o", "--output", "--coords", "--save-weights", "--load-weights"}, {});
  args.expect_positionals(3, 3, "MODEL CAGE DEFORMED_CAGE");
  const std::string model_path = args.positionals()[0];
  const std::string cage_path = args.positionals()[1];
  const std::string deformed_path = args.positionals()[2];
  const auto output = args.get("-o") ? args.get("-o") : args.get("--output");
  if (!output) throw OptionError("deform: -o OUT.obj|.off|.ply|.gltf|.glb is required");
  const auto coords = args.get("--coords");
  const CoordinateType type = parse_coords(coords.value_or("mvc"));

  const auto t0 = std::chrono::steady_clock::now();
  // Bound and moved in the cage's frame (prepare_model.h), which keeps any scale and place in
  // range; every vertex of the model file is moved, those of no face too.
  const Mesh model_file = read_mesh(model_path);
  const Mesh cage_file = read_mesh(cage_path);
  const ModelFrame frame = model_frame(bounding_box(cage_file.V));
  const Mesh model = frame.to_frame(model_file), cage = frame.to_frame(cage_file);
  const Mesh deformed = frame.to_frame(read_mesh(deformed_path));
  if (deformed.V.size() != cage.V.size()) {
    throw InputError(deformed_path, "has " + std::to_string(deformed.V.size()) + " vertices but " +
                                        cage_path + " has " + std::to_string(cage.V.size()) +
                                        " (a deformed cage keeps the cage's vertices)");
  }
  if (deformed.F != cage.F) {
    throw InputError(deformed_path, "its faces differ from those of " + cage_path +
                                        " (a deformed cage keeps the cage's face list and order)");
  }
  std::fprintf(stderr, "load: %s (%zu vertices), cage %zu faces (%.3f s)\n", model_path.c_str(),
               model.V.size(), cage.F.size(), seconds_since(t0));

  const auto t_bind = std::chrono::steady_clock::now();
  CageBinding binding;
  if (auto load = args.get("--load-weights")) {
    binding = load_binding(*load);
    if (coords && binding.type != type) {
      throw OptionError("--coords " + *coords + " but " + *load + " holds " +
                        coordinate_type_name(binding.type) + " coordinates");
    }
    check_binding_matches(binding, *load, model, model_path, cage, cage_path);
    std::fprintf(stderr, "bind: loaded %s coordinates from %s (%.3f s)\n",
                 coordinate_type_name(binding.type), load->c_str(), seconds_since(t_bind));
  } else {
    try {
      binding = bind_to_cage(model.V, cage, type);
    } catch (const InputError& e) {
      throw InputError(cage_path, e.what());  // the message names "cage": name the file instead
    }
    std::fprintf(stderr, "bind: %s coordinates, %d x %ld weights (%.3f s)\n",
                 coordinate_type_name(type), binding.num_points(),
                 static_cast<long>(binding.weights.cols()), seconds_since(t_bind));
  }
  if (binding.type == CoordinateType::Green) {
    // Green's phi sums to the winding number: 1 inside the cage, 0 outside.
    int outside = 0;  // of the vertices that faces use: the others are no part of the surface
    std::vector<char> used(model.V.size(), 0);
    for (const Tri& t : model.F) used[t[0]] = used[t[1]] = used[t[2]] = 1;
    for (int p = 0; p < binding.num_points(); ++p) {
      if (used[p] && std::abs(binding.vertex_weights().row(p).sum() - 1.0) > 1e-3) ++outside;
    }
    if (outside > 0) {
      std::fprintf(stderr,
                   "warning: %d model vertices are not inside the cage; Green coordinates "
                   "do not carry them with it\n",
                   outside);
    }
  }
  if (auto save = args.get("--save-weights")) {
    save_binding(*save, binding);
    std::fprintf(stderr, "saved the binding to %s\n", save->c_str());
  }

  const auto t_deform = std::chrono::steady_clock::now();
  Mesh out;
  out.V = frame.to_model(Mesh{deform(binding, deformed), {}}).V;
  out.F = model.F;
  const double deform_seconds = seconds_since(t_deform);
  write_mesh(*output, out);
  std::fprintf(stderr, "wrote %s: %zu vertices, %zu faces (deform %.3f s, total %.3f s)\n",
               output->c_str(), out.V.size(), out.F.size(), deform_seconds, seconds_since(t0));
  return 0;
}

}  // namespace autocage::cli
