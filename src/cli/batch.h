// generate on many models: each model runs in its own child process (this same executable's
// `generate`), so that a bad file, an invalid cage, a crash or a hang in one model stops only that
// model. The parent starts up to `jobs` children at once, stops one that overruns `timeout`, and
// sums up each model in one line of stderr and, with a report, one JSON line.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace autocage::cli {

struct BatchOptions {
  std::vector<std::string> models;         // the model files, in order
  std::string folder;                      // where the cages go (made if missing)
  std::optional<std::string> report;       // JSON lines, one per model, in the models' order
  std::vector<int> budgets;                // the face budgets (several: nested cages)
  std::vector<std::string> child_options;  // what each child's generate is given besides its
                                           // model, -o and --report
  int jobs = 1;                            // children at once
  double timeout = 0;                      // seconds a child may run (0: no limit)
};

/// The cage files of `model` in `folder`: FOLDER/NAME.obj, or FOLDER/NAME.B.obj for each budget B
/// of a nested run (NAME the model's file name without its extension).
std::vector<std::string> batch_outputs(const std::string& model, const std::string& folder,
                                       const std::vector<int>& budgets);

/// Runs the batch; returns the exit code (0 every model ok, 1 any not). Raises OptionError before
/// starting anything for a batch it cannot run as asked (no models, two models with the same
/// cage file, a folder that is a file).
int run_batch(const BatchOptions& options);

}  // namespace autocage::cli
