// A JSON account of a pipeline run: every parameter, every stage's figures, and the contraction's
// per-iteration record. The CLI's --report and the viewer's report export write this.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/pipeline.h"

namespace autocage {

/// The stages of the history from the start to `last` (inclusive), in pipeline order: the
/// consecutive steps of one stage together.
struct StageRecord {
  Stage stage = Stage::Model;
  size_t first = 0, last = 0;  // history indices of its steps
  double seconds = 0;          // their sum
  std::string summary;         // one line for the whole stage
};
std::vector<StageRecord> stage_records(const Pipeline& pipeline, size_t last);

/// The report of the states from the start up to the pipeline's cursor: "model", "parameters",
/// "stages" (one entry per stage reached: name, seconds, steps, summary, faces and vertices of its
/// product, and its own figures) and "seconds" (their sum).
nlohmann::json pipeline_report(const Pipeline& pipeline);

}  // namespace autocage
