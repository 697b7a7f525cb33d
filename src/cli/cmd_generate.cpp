// autocage generate: the whole pipeline from a model file to a cage file; with a list of face
// budgets, nested cages (core/nested.h); with several models, a batch (cli/batch.h).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli/args.h"
#include "cli/batch.h"
#include "cli/commands.h"
#include "cli/stage_log.h"
#include "core/check.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/nested.h"
#include "core/options.h"
#include "core/pipeline.h"
#include "core/report.h"

namespace autocage::cli {

namespace {

namespace fs = std::filesystem;

void print_help() {
  std::printf(
      "usage: autocage generate MODEL -o CAGE.obj|.off|.ply|.gltf|.glb [options]\n"
      "       autocage generate MODEL -o CAGE.obj --faces 1000,300,100 [options]\n"
      "       autocage generate MODEL... [--list FILE] -o DIR/ [--jobs N] [--timeout S] "
      "[options]\n\n"
      "Builds a cage around MODEL: bounding volume, BV tree, convex hull of the leaves, "
      "triangular\n"
      "net, elastic contraction. With --faces N the model's offset shell is decimated to N\n"
      "faces by collapses tested against the model (see --decimation, --net), its edges\n"
      "flipped and the cage settled. One line per stage goes to stderr.\n\n"
      "  -o, --output FILE   the cage (.obj, .off, .ply, .gltf or .glb), written atomically\n"
      "  --params FILE.json  parameters as a JSON object {\"name\": value}; flags override it\n"
      "  --report FILE.json  every parameter, every stage's figures and the energy per iteration\n"
      "  -v, --verbose       one line per step as well (contraction and settle iterations,\n"
      "                      batches of collapses)\n"
      "  --no-check          the same as --validate off: skip the final validation\n\n"
      "The cage is validated at the end (closed, manifold, outward, no self-intersection, no\n"
      "contact, the model inside); if it is not valid nothing is written and the exit code is "
      "1.\n\n"
      "Nested cages: --faces 1000,300,100 (strictly decreasing) makes one cage per budget,\n"
      "finest first, each around the one before it: the pipeline runs again with the finer cage\n"
      "as its model (relative lengths are then of that cage's diagonal) and checks the coarser\n"
      "cage against it. They are written as CAGE.1000.obj, CAGE.300.obj, CAGE.100.obj, and only\n"
      "if every level is valid; --report lists every level.\n\n"
      "Batch: with several models, --list FILE (one path a line; blank lines and lines starting\n"
      "with # are skipped) or -o DIR/ (a folder, made if missing), each model runs in its own\n"
      "process and its cage goes to DIR/NAME.obj (NAME the model's file name without its\n"
      "extension); a model that fails does not stop the others.\n"
      "  --report FILE.jsonl one JSON line per model: path, status (ok, invalid, refused,\n"
      "                      crashed), reason, output, faces, measures, seconds\n"
      "  --jobs N            models run at once (default 1)\n"
      "  --timeout S         a model still running after S seconds is stopped (crashed)\n"
      "Exit codes: 0 every model ok, 1 any failed, 2 bad usage.\n\n"
      "pipeline options (relative lengths are fractions of the model's bbox diagonal; on/off\n"
      "options alone mean on):\n");
  print_pipeline_options();
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// What one run of generate was asked for.
struct Request {
  std::string model_path, output;
  std::optional<std::string> report;
  PipelineOptions options;
  std::vector<int> budgets;
  bool verbose = false;
};

Mesh load_model(const std::string& path) {
  const auto t0 = std::chrono::steady_clock::now();
  Mesh model = read_mesh(path);
  std::fprintf(stderr, "load: %s, %zu vertices, %zu faces (%.3f s)\n", path.c_str(), model.V.size(),
               model.F.size(), seconds_since(t0));
  return model;
}

// The pipeline's refusal of a model (no extent), as a problem of its file.
template <class Make>
auto naming_file(const std::string& path, Make make) {
  try {
    return make();
  } catch (const InputError& e) {
    throw InputError(path, e.what());
  }
}

void print_check(const char* what, const CageCheck& check, bool measure) {
  char hausdorff[64] = "";
  if (measure) {
    std::snprintf(hausdorff, sizeof hausdorff, ", Hausdorff %.4f", check.hausdorff_cage_to_model);
  }
  std::fprintf(stderr, "%s: %s; %d faces, volume ratio %.3f (to hull %.3f)%s (%.3f s)\n", what,
               check.valid() ? "valid" : "NOT valid", check.faces, check.volume_ratio,
               check.hull_volume_ratio, hausdorff, check.seconds);
}

void write_report(const std::optional<std::string>& path, const nlohmann::json& report) {
  if (path) write_file_atomic(*path, report.dump(2) + "\n");
}

int generate_one(const Request& q) {
  const auto t0 = std::chrono::steady_clock::now();
  Mesh model = load_model(q.model_path);
  PipelineOptions options = q.options;
  options.faces = q.budgets[0];
  Pipeline pipeline =
      naming_file(q.model_path, [&] { return Pipeline(std::move(model), options); });
  say_what_was_ignored(pipeline.preparation());
  StageLog log(pipeline, q.verbose);
  pipeline.run([&](const StepReport& r) {
    log.step(r);
    return true;
  });
  log.finish();

  const PipelineState& state = pipeline.state();
  const nlohmann::json report = pipeline_report(pipeline);
  if (state.check) {
    print_check("check", *state.check, options.measure);
    if (!state.check->valid()) {
      write_report(q.report, report);
      throw Error(q.output + ": not written, the cage is not valid: " + state.check->reason);
    }
  }
  write_mesh(q.output, pipeline.preparation().frame.to_model(*state.cage));
  write_report(q.report, report);
  std::fprintf(stderr, "wrote %s: %zu vertices, %zu faces (total %.3f s)\n", q.output.c_str(),
               state.cage->V.size(), state.cage->F.size(), seconds_since(t0));
  return 0;
}

int generate_nested(const Request& q) {
  const auto t0 = std::chrono::steady_clock::now();
  Mesh model = load_model(q.model_path);
  NestedCages nested = naming_file(
      q.model_path, [&] { return NestedCages(std::move(model), q.options, q.budgets); });
  const size_t n = nested.level_count();
  auto path = [&](size_t i) { return level_path(q.output, nested.budget(i)); };
  auto around = [&](size_t i) { return i == 0 ? std::string("the model") : path(i - 1); };
  auto announce = [&](size_t i) {
    std::fprintf(stderr, "level %zu of %zu: %d faces around %s\n", i + 1, n, nested.budget(i),
                 around(i).c_str());
  };
  announce(0);
  std::unique_ptr<StageLog> log = std::make_unique<StageLog>(nested.level(0), q.verbose);
  size_t logged = 0;
  nested.run([&](const StepReport& r) {
    if (nested.current() != logged) {
      log->finish();
      logged = nested.current();
      announce(logged);
      log = std::make_unique<StageLog>(nested.level(logged), q.verbose);
    }
    log->step(r);
    return true;
  });
  log->finish();

  for (size_t i = 0; i < nested.levels_started(); ++i) {
    const PipelineState& s = nested.level(i).state();
    if (!s.check) continue;
    const std::string what = "check of " + path(i) + " around " + around(i);
    print_check(what.c_str(), *s.check, q.options.measure);
  }
  const nlohmann::json report = nested_report(nested);
  if (auto failed = nested.failed_level()) {
    write_report(q.report, report);
    throw Error(path(*failed) + ": not written, the cage is not valid around " + around(*failed) +
                ": " + nested.level(*failed).state().check->reason + " (no level written)");
  }
  for (size_t i = 0; i < n; ++i) write_mesh(path(i), nested.cage(i));
  write_report(q.report, report);
  for (size_t i = 0; i < n; ++i) {
    const Mesh& cage = *nested.level(i).state().cage;
    std::fprintf(stderr, "wrote %s: %zu vertices, %zu faces\n", path(i).c_str(), cage.V.size(),
                 cage.F.size());
  }
  std::fprintf(stderr, "total %.3f s\n", seconds_since(t0));
  return 0;
}

// The paths of a --list file: one a line, blank lines and # comments skipped.
std::vector<std::string> read_model_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the list of models");
  std::vector<std::string> paths;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const size_t last = line.find_last_not_of(" \t");
    paths.push_back(line.substr(first, last - first + 1));
  }
  if (in.bad()) throw InputError(path, "cannot read the list of models");
  return paths;
}

// -o names a folder: it ends with a slash or is one.
bool names_folder(const std::string& output) {
  std::error_code ec;
  return output.back() == '/' || fs::is_directory(output, ec);
}

// The options each model's own `autocage generate` is given: the pipeline's, as this one got them.
std::vector<std::string> forwarded_options(const Args& args) {
  std::vector<std::string> out;
  if (auto params = args.get("--params")) out.push_back("--params=" + *params);
  for (const OptionInfo& o : option_list()) {
    if (auto v = args.get("--" + o.name)) out.push_back("--" + o.name + "=" + *v);
  }
  if (args.has("--no-check")) out.push_back("--no-check");
  return out;
}

}  // namespace

int cmd_generate(const Argv& argv) {
  if (wants_help(argv)) {
    print_help();
    return 0;
  }
  std::set<std::string> valued = {"-o", "--output", "--report", "--list", "--jobs", "--timeout"},
                        toggles;
  add_pipeline_options(valued, toggles);
  const Args args(argv, valued, {"-v", "--verbose", "--no-check"}, toggles);
  const auto output = args.get("-o") ? args.get("-o") : args.get("--output");
  if (!output || output->empty()) throw OptionError("generate: -o CAGE.obj|.off|.ply|.gltf|.glb is required");

  Request q;
  q.output = *output;
  q.report = args.get("--report");
  q.verbose = args.has("-v") || args.has("--verbose");
  q.options = pipeline_options(args, {"faces"});
  q.options.watched = q.verbose;  // only a verbose log shows the steps
  if (args.has("--no-check")) q.options.validate = false;
  q.budgets = args.get("--faces") ? parse_face_budgets(*args.get("--faces"))
                                  : std::vector<int>{q.options.faces};

  std::vector<std::string> models = args.positionals();
  if (auto list = args.get("--list")) {
    const std::vector<std::string> listed = read_model_list(*list);
    models.insert(models.end(), listed.begin(), listed.end());
  }
  if (models.size() > 1 || args.has("--list") || names_folder(q.output)) {
    BatchOptions batch;
    batch.models = models;
    batch.folder = q.output;
    batch.report = q.report;
    batch.budgets = q.budgets;
    batch.child_options = forwarded_options(args);
    batch.jobs = args.get_int("--jobs", 1, 256).value_or(1);
    batch.timeout = args.get_double("--timeout", 0, 1e7).value_or(0);
    return run_batch(batch);
  }
  if (args.has("--jobs") || args.has("--timeout")) {
    throw OptionError("--jobs and --timeout are for a batch (several models or -o DIR/)");
  }
  args.expect_positionals(1, 1, "one MODEL");
  q.model_path = models[0];
  return q.budgets.size() == 1 ? generate_one(q) : generate_nested(q);
}

}  // namespace autocage::cli
