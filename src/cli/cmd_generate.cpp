// autocage generate: the whole pipeline from a model file to a cage file.
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/check.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/options.h"
#include "core/pipeline.h"
#include "core/report.h"

namespace autocage::cli {

namespace {

void print_help() {
  std::printf(
      "usage: autocage generate MODEL -o CAGE.obj|.off|.ply|.gltf|.glb [options]\n\n"
      "Builds a cage around MODEL: bounding volume, BV tree, convex hull of the leaves, "
      "triangular\n"
      "net, elastic contraction. With --faces N the net comes from the model's offset shell\n"
      "(see --net) and the contracted net is decimated to N faces, its edges flipped and the\n"
      "cage settled. One line per stage goes to stderr.\n\n"
      "  -o, --output FILE   the cage (.obj, .off, .ply, .gltf or .glb), written atomically\n"
      "  --params FILE.json  parameters as a JSON object {\"name\": value}; flags override it\n"
      "  --report FILE.json  every parameter, every stage's figures and the energy per iteration\n"
      "  -v, --verbose       one line per step as well (contraction and settle iterations,\n"
      "                      batches of collapses)\n"
      "  --no-check          the same as --validate off: skip the final validation\n\n"
      "The cage is validated at the end (closed, manifold, outward, no self-intersection, no\n"
      "contact, the model inside); if it is not valid nothing is written and the exit code is "
      "1.\n\n"
      "pipeline options (relative lengths are fractions of the model's bbox diagonal; on/off\n"
      "options alone mean on):\n");
  print_pipeline_options();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int cmd_generate(const Argv& argv) {
  if (wants_help(argv)) {
    print_help();
    return 0;
  }
  std::set<std::string> valued = {"-o", "--output", "--report"}, toggles;
  add_pipeline_options(valued, toggles);
  const Args args(argv, valued, {"-v", "--verbose", "--no-check"}, toggles);
  args.expect_positionals(1, 1, "one MODEL");
  const std::string model_path = args.positionals()[0];
  const auto output = args.get("-o") ? args.get("-o") : args.get("--output");
  if (!output) throw OptionError("generate: -o CAGE.obj|.off|.ply|.gltf|.glb is required");
  const bool verbose = args.has("-v") || args.has("--verbose");
  PipelineOptions options = pipeline_options(args);
  if (args.has("--no-check")) options.validate = false;

  const auto t0 = std::chrono::steady_clock::now();
  Mesh model = read_mesh(model_path);
  std::fprintf(stderr, "load: %s, %zu vertices, %zu faces (%.3f s)\n", model_path.c_str(),
               model.V.size(), model.F.size(), seconds_since(t0));

  Pipeline pipeline = [&] {
    try {
      return Pipeline(std::move(model), options);
    } catch (const InputError& e) {
      throw InputError(model_path, e.what());
    }
  }();
  if (const std::string dropped = pipeline.preparation().summary(); !dropped.empty())
    std::fprintf(stderr, "%s\n", dropped.c_str());
  const bool tty = isatty(fileno(stderr));
  // One line per stage when it ends (the next stage's first step has come, or the run ended);
  // with -v one per step too; on a terminal, a progress line meanwhile.
  size_t printed = 0;  // stages printed so far
  bool progress_shown = false;
  const auto print_finished_stages = [&](bool all) {
    const std::vector<StageRecord> records = stage_records(pipeline, pipeline.cursor());
    const size_t finished = all ? records.size() : records.size() - 1;
    for (; printed < finished; ++printed) {
      if (progress_shown) std::fprintf(stderr, "\r\033[K");
      progress_shown = false;
      const StageRecord& r = records[printed];
      if (r.stage == Stage::Model) {
        std::fprintf(stderr, "%s (%.3f s: validation %.3f s, BVH %.3f s)\n", r.summary.c_str(),
                     r.seconds, pipeline.validation_seconds(), pipeline.bvh_seconds());
      } else {
        std::fprintf(stderr, "%s (%.3f s)\n", r.summary.c_str(), r.seconds);
      }
    }
  };
  Stage current = Stage::Model;
  pipeline.run([&](const StepReport& r) {
    if (r.stage != current) print_finished_stages(false);
    current = r.stage;
    const bool multi_step =
        r.stage == Stage::Contract || r.stage == Stage::Decimate || r.stage == Stage::Settle;
    if (verbose && multi_step) {
      std::fprintf(stderr, "  %s (%.3f s)\n", r.summary.c_str(), r.seconds);
    } else if (tty && multi_step) {
      std::fprintf(stderr, "\r\033[K%s", r.summary.c_str());
      progress_shown = true;
    }
    return true;
  });
  print_finished_stages(true);

  const PipelineState& state = pipeline.state();
  const Mesh& cage = *state.cage;
  const nlohmann::json report = pipeline_report(pipeline);
  if (state.check) {
    const CageCheck& check = *state.check;
    char hausdorff[64] = "";
    if (options.measure) {
      std::snprintf(hausdorff, sizeof hausdorff, ", Hausdorff %.4f", check.hausdorff_cage_to_model);
    }
    std::fprintf(stderr, "check: %s; %d faces, volume ratio %.3f (to hull %.3f)%s (%.3f s)\n",
                 check.valid() ? "valid" : "NOT valid", check.faces, check.volume_ratio,
                 check.hull_volume_ratio, hausdorff, check.seconds);
    if (!check.valid()) {
      if (auto path = args.get("--report")) write_file_atomic(*path, report.dump(2) + "\n");
      throw Error(*output + ": not written, the cage is not valid: " + check.reason);
    }
  }
  write_mesh(*output, pipeline.preparation().frame.to_model(cage));
  if (auto path = args.get("--report")) write_file_atomic(*path, report.dump(2) + "\n");
  std::fprintf(stderr, "wrote %s: %zu vertices, %zu faces (total %.3f s)\n", output->c_str(),
               cage.V.size(), cage.F.size(), seconds_since(t0));
  return 0;
}

}  // namespace autocage::cli
