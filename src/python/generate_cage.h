// What `autocage generate` does between reading the model and writing the cage: the pipeline run
// to its end (its cage stage validates the cage), and its report; with several face budgets the
// nested cages of core/nested.h. The command and the module run the same core calls, so the
// module's cages are the command's.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/mesh.h"
#include "core/pipeline.h"

namespace autocage::python {

struct GeneratedCage {
  Mesh cage;
  nlohmann::json report;  // pipeline_report(), with "check" when validated
  bool valid = true;      // the check passed (true when not validated)
  std::string reason;     // why it did not ("" if valid)
  bool finished = true;   // false: keep_going stopped the pipeline, and the rest is empty
};

/// Runs the pipeline on `model` with `options` (validated). `keep_going` is asked after every
/// step, from the calling thread; it stops the run by returning false. Raises InputError for a
/// model the pipeline refuses (no extent), with the core's message.
GeneratedCage generate_cage(Mesh model, const PipelineOptions& options,
                            const std::function<bool()>& keep_going);

/// The nested cages of `budgets` (parse_face_budgets), finest first: one GeneratedCage per level
/// made, its report level_report()'s. A level that fails its check is the last one returned
/// (valid false); one that keep_going stops, the last with finished false.
std::vector<GeneratedCage> generate_nested_cages(Mesh model, const PipelineOptions& options,
                                                 const std::vector<int>& budgets,
                                                 const std::function<bool()>& keep_going);

}  // namespace autocage::python
