#include "python/generate_cage.h"

#include "core/report.h"

namespace autocage::python {

GeneratedCage generate_cage(Mesh model, const PipelineOptions& options,
                            const std::function<bool()>& keep_going) {
  Pipeline pipeline(std::move(model), options);
  GeneratedCage out;
  pipeline.run([&](const StepReport&) {
    out.finished = keep_going();
    return out.finished;
  });
  if (!out.finished) return out;
  const PipelineState& state = pipeline.state();
  out.cage = *state.cage;
  out.report = pipeline_report(pipeline);
  if (state.check) {
    out.valid = state.check->valid();
    out.reason = state.check->reason;
  }
  return out;
}

}  // namespace autocage::python
