#include "python/generate_cage.h"

#include "core/nested.h"
#include "core/report.h"

namespace autocage::python {

namespace {

// The cage, report and verdict of a pipeline run to its end.
GeneratedCage outcome(const Pipeline& pipeline, nlohmann::json report) {
  GeneratedCage out;
  const PipelineState& state = pipeline.state();
  out.cage = pipeline.preparation().frame.to_model(*state.cage);
  out.report = std::move(report);
  if (state.check) {
    out.valid = state.check->valid();
    out.reason = state.check->reason;
  }
  return out;
}

}  // namespace

GeneratedCage generate_cage(Mesh model, const PipelineOptions& options,
                            const std::function<bool()>& keep_going) {
  Pipeline pipeline(std::move(model), options);
  bool finished = true;
  pipeline.run([&](const StepReport&) { return finished = keep_going(); });
  if (!finished) return GeneratedCage{{}, {}, true, "", false};
  return outcome(pipeline, pipeline_report(pipeline));
}

std::vector<GeneratedCage> generate_nested_cages(Mesh model, const PipelineOptions& options,
                                                 const std::vector<int>& budgets,
                                                 const std::function<bool()>& keep_going) {
  NestedCages nested(std::move(model), options, budgets);
  bool finished = true;
  nested.run([&](const StepReport&) { return finished = keep_going(); });
  std::vector<GeneratedCage> levels;
  for (size_t i = 0; i < nested.levels_started(); ++i) {
    if (!nested.level(i).done()) break;
    levels.push_back(outcome(nested.level(i), level_report(nested, i)));
  }
  if (!finished) levels.push_back(GeneratedCage{{}, {}, true, "", false});
  return levels;
}

}  // namespace autocage::python
