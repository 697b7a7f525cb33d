// A JSON account of a pipeline run: every parameter, every stage's figures, and the contraction's
// per-iteration record. The CLI's --report and the viewer's report export write this.
#pragma once

#include <nlohmann/json.hpp>

#include "core/pipeline.h"

namespace autocage {

/// The report of the states from the start up to the pipeline's cursor.
nlohmann::json pipeline_report(const Pipeline& pipeline);

}  // namespace autocage
