// `autocage check MODEL CAGE`: validates a cage against its model (docs/cage-quality.md) and prints
// its checks and measures. The exit code says whether the cage is valid.
#include <cstdio>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/check.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/prepare_model.h"

namespace autocage::cli {

namespace {

constexpr const char* kHelp =
    R"(usage: autocage check MODEL CAGE [--json] [--clearance C] [--samples N]

Validates CAGE against MODEL and prints every check and measure. The checks, in order:
  1. closed: every edge in exactly two faces
  2. 2-manifold: no edge in more than two faces, no bow-tie vertex
  3. outward oriented: neighbouring faces agree, positive signed volume
  4. no self-intersection: no two cage triangles meet beyond their shared vertices or edge,
     no zero-area face
  5. no contact: no cage triangle within the clearance of a model triangle
  6. every model vertex strictly inside the cage
  7. random points of the model's surface strictly inside the cage
Measures: faces, vertices, face ratio, volume ratio to the model (closed models) and to the
convex hull of the model's vertices, Hausdorff distances both ways and the mean distance
cage->model (relative to the model's bounding-box diagonal), min angle and max aspect ratio of
the cage's triangles, min cage-model distance, time.

options:
  --json            print the report as JSON on stdout instead of text
  --clearance C     contact distance relative to the model's bbox diagonal, in [0, 1]
                    (default 0: only touching or crossing counts as contact)
  --samples N       random model surface points tested for check 7 (default 4096)
  --cage-samples N  about this many equal pieces of the cage for its mean distance (default 4096)
  --seed S          seed of the surface samples (default 1)
  -h, --help        show this help

Models: OBJ, OFF (also COFF), STL, PLY and glTF (.gltf, .glb).
Exit codes: 0 valid, 1 not valid (the reason on stderr), 2 bad input or usage.
)";

}  // namespace

int cmd_check(const Argv& argv) {
  if (wants_help(argv)) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  const Args args(argv, {"--clearance", "--samples", "--cage-samples", "--seed"}, {"--json"});
  args.expect_positionals(2, 2, "MODEL CAGE");
  CheckOptions options;
  options.clearance = args.get_double("--clearance", 0, 1).value_or(options.clearance);
  options.surface_samples =
      args.get_int("--samples", 0, 100000000).value_or(options.surface_samples);
  options.cage_samples =
      args.get_int("--cage-samples", 0, 100000000).value_or(options.cage_samples);
  options.seed = static_cast<uint32_t>(
      args.get_int("--seed", 0, 2147483647).value_or(static_cast<int>(options.seed)));

  const std::string& model_path = args.positionals()[0];
  const std::string& cage_path = args.positionals()[1];
  const Mesh model = read_mesh(model_path);
  const Mesh cage = read_mesh(cage_path);
  const CageCheck check = check_cage(model, cage, options);
  say_what_was_ignored({{}, check.duplicate_faces, check.unused_vertices});

  if (args.has("--json")) {
    std::printf("%s\n", check_to_json(check).dump(2).c_str());
  } else {
    std::printf("model: %s (%zu vertices, %zu faces)\ncage:  %s\n%s", model_path.c_str(),
                model.V.size(), model.F.size(), cage_path.c_str(), check_to_text(check).c_str());
  }
  std::fflush(stdout);
  if (!check.valid()) {
    std::fprintf(stderr, "error: %s: not valid: %s\n", cage_path.c_str(), check.reason.c_str());
    return 1;
  }
  return 0;
}

}  // namespace autocage::cli
