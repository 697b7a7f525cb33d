// autocage generate: the whole pipeline from a model file to a cage file.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <future>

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
      "(see --net) and the contracted net is decimated to N faces. One line per stage goes to\n"
      "stderr.\n\n"
      "  -o, --output FILE   the cage (.obj, .off, .ply, .gltf or .glb), written atomically\n"
      "  --params FILE.json  parameters as a JSON object {\"name\": value}; flags override it\n"
      "  --report FILE.json  every parameter, every stage's figures and the energy per iteration\n"
      "  -v, --verbose       one line per contraction iteration\n"
      "  --no-check          skip the final validation (see autocage check)\n"
      "  --measure           also measure the cage's distances to the model (Hausdorff both "
      "ways,\n"
      "                      mean distance), as autocage check does, for stderr and the report\n\n"
      "The cage is validated at the end (closed, manifold, outward, no self-intersection, no\n"
      "contact, the model inside); if it is not valid nothing is written and the exit code is "
      "1.\n\n"
      "pipeline options (relative lengths are fractions of the model's bbox diagonal):\n");
  for (const OptionInfo& o : option_list()) {
    std::printf("  --%-18s %s\n  %-20s (%s; default %s)\n", o.name.c_str(), o.help.c_str(), "",
                o.allowed.c_str(), get_option(PipelineOptions{}, o.name).c_str());
  }
}

}  // namespace

int cmd_generate(const Argv& argv) {
  if (wants_help(argv)) {
    print_help();
    return 0;
  }
  std::set<std::string> valued = {"-o", "--output", "--params", "--report"};
  for (const OptionInfo& o : option_list()) valued.insert("--" + o.name);
  const Args args(argv, valued, {"-v", "--verbose", "--no-check", "--measure"});
  args.expect_positionals(1, 1, "one MODEL");
  const std::string model_path = args.positionals()[0];
  const auto output = args.get("-o") ? args.get("-o") : args.get("--output");
  if (!output) throw OptionError("generate: -o CAGE.obj|.off|.ply|.gltf|.glb is required");
  const bool verbose = args.has("-v") || args.has("--verbose");

  PipelineOptions options;
  if (auto params = args.get("--params")) options = load_options(*params);
  for (const OptionInfo& o : option_list()) {
    if (auto v = args.get("--" + o.name)) set_option(options, o.name, *v);
  }
  validate_options(options);

  const auto t0 = std::chrono::steady_clock::now();
  Mesh model = read_mesh(model_path);
  const double load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "load: %s, %zu vertices, %zu faces (%.3f s)\n", model_path.c_str(),
               model.V.size(), model.F.size(), load_seconds);

  Pipeline pipeline = [&] {
    try {
      return Pipeline(std::move(model), options);
    } catch (const InputError& e) {
      throw InputError(model_path, e.what());
    }
  }();
  const bool tty = isatty(fileno(stderr));
  const bool validate = !args.has("--no-check");
  double contract_seconds = 0;
  // The check's hull of the model (qhull, one thread) is made while the cage stage decimates,
  // which leaves a core idle: it starts when the contraction has converged.
  std::shared_future<double> hull_volume;
  pipeline.run([&](const StepReport& r) {
    if (r.stage == Stage::Contract) {
      contract_seconds += r.seconds;
      if (validate && !hull_volume.valid() && pipeline.state().contract.converged) {
        hull_volume = std::async(std::launch::async,
                                 [&model = pipeline.model()] { return model_hull_volume(model); });
      }
      if (verbose) {
        std::fprintf(stderr, "%s (%.3f s)\n", r.summary.c_str(), r.seconds);
      } else if (tty && r.iteration % 10 == 0) {
        std::fprintf(stderr, "\rcontract: iteration %d, E %.6g, moved %d   ", r.iteration, r.energy,
                     r.moved);
      }
      return true;
    }
    if (r.stage == Stage::Cage) {
      const ContractState& c = pipeline.state().contract;
      if (tty && !verbose) std::fprintf(stderr, "\r");
      std::fprintf(stderr, "contract: %d iterations, E %.6g -> %.6g (%.3f s)\n", c.iteration,
                   c.start_energy, c.energy, contract_seconds);
    }
    std::fprintf(stderr, "%s (%.3f s)\n", r.summary.c_str(), r.seconds);
    return true;
  });

  const Mesh& cage = *pipeline.state().cage;
  nlohmann::json report = pipeline_report(pipeline);
  if (validate) {
    CheckOptions check_options;
    check_options.model_hull_volume = hull_volume;
    // Validity needs none of the distances, which took most of the check's time (on the
    // 23k-face cow 8 of its 12 ms, on the 73k-face mushroom 23 of 30).
    check_options.distances = args.has("--measure");
    const CageCheck check = check_cage(pipeline.model(), pipeline.model_bvh(), cage, check_options);
    report["check"] = check_to_json(check);
    char hausdorff[64] = "";
    if (check_options.distances) {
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
  write_mesh(*output, cage);
  if (auto path = args.get("--report")) write_file_atomic(*path, report.dump(2) + "\n");
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "wrote %s: %zu vertices, %zu faces (total %.3f s)\n", output->c_str(),
               cage.V.size(), cage.F.size(), total);
  return 0;
}

}  // namespace autocage::cli
