#include "python/generate_cage.h"

#include <future>

#include "core/check.h"
#include "core/report.h"

namespace autocage::python {

GeneratedCage generate_cage(Mesh model, const PipelineOptions& options, bool check, bool measure,
                            const std::function<bool()>& keep_going) {
  Pipeline pipeline(std::move(model), options);
  // As the command does: the check's hull of the model is made while the cage stage decimates.
  std::shared_future<double> hull_volume;
  GeneratedCage out;
  pipeline.run([&](const StepReport& r) {
    if (r.stage == Stage::Contract && check && !hull_volume.valid() &&
        pipeline.state().contract.converged) {
      hull_volume = std::async(std::launch::async,
                               [&model = pipeline.model()] { return model_hull_volume(model); });
    }
    out.finished = keep_going();
    return out.finished;
  });
  if (!out.finished) return out;

  out.cage = *pipeline.state().cage;
  out.report = pipeline_report(pipeline);
  if (check) {
    CheckOptions check_options;
    check_options.model_hull_volume = hull_volume;
    check_options.distances = measure;
    const CageCheck result =
        check_cage(pipeline.model(), pipeline.model_bvh(), out.cage, check_options);
    out.report["check"] = check_to_json(result);
    out.valid = result.valid();
    out.reason = result.reason;
  }
  return out;
}

}  // namespace autocage::python
