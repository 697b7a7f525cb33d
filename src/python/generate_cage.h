// What `autocage generate` does between reading the model and writing the cage: the pipeline run
// to its end, its report and the check. It follows src/cli/cmd_generate.cpp call for call, so the
// module's cage is the command's; when the core has one function for this, both call that and
// this function goes.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>

#include "core/mesh.h"
#include "core/pipeline.h"

namespace autocage::python {

struct GeneratedCage {
  Mesh cage;
  nlohmann::json report;  // pipeline_report(), with "check" (check_to_json()) when checked
  bool valid = true;      // the check passed (true when not checked)
  std::string reason;     // why it did not ("" if valid)
  bool finished = true;   // false: keep_going stopped the pipeline, and the rest is empty
};

/// Runs the pipeline on `model` with `options` (validated), then checks the cage (with `check`)
/// as the command does, measuring its distances with `measure`. `keep_going` is asked after every
/// step, from the calling thread; it stops the run by returning false. Raises InputError for a
/// model the pipeline refuses (no extent), with the core's message.
GeneratedCage generate_cage(Mesh model, const PipelineOptions& options, bool check, bool measure,
                            const std::function<bool()>& keep_going);

}  // namespace autocage::python
