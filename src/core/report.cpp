#include "core/report.h"

#include "core/options.h"

namespace autocage {

nlohmann::json pipeline_report(const Pipeline& pipeline) {
  using nlohmann::json;
  const Mesh& model = pipeline.model();
  json j;
  j["model"] = {{"vertices", model.V.size()},
                {"faces", model.F.size()},
                {"bbox_diagonal", pipeline.diagonal()}};
  j["parameters"] = options_to_json(pipeline.options());

  json stages = json::object();
  json iterations = json::array();
  double contract_seconds = 0;
  for (size_t i = 1; i <= pipeline.cursor(); ++i) {
    const StepReport& r = pipeline.report(i);
    if (r.stage == Stage::Contract) {
      contract_seconds += r.seconds;
      iterations.push_back({{"iteration", r.iteration},
                            {"energy", r.energy},
                            {"moved", r.moved},
                            {"rejected", r.rejected},
                            {"max_move", r.max_move},
                            {"step", r.step},
                            {"seconds", r.seconds}});
      continue;
    }
    stages[stage_name(r.stage)] = {{"seconds", r.seconds}, {"summary", r.summary}};
  }
  const PipelineState& s = pipeline.state();
  if (s.stage >= Stage::Tree && s.tree) {
    stages["tree"]["nodes"] = s.tree->nodes.size();
    stages["tree"]["leaves"] = s.tree->leaves.size();
  }
  if (s.stage >= Stage::Hull && s.hull) {
    stages["hull"]["vertices"] = s.hull->V.size();
    stages["hull"]["faces"] = s.hull->F.size();
    stages["hull"]["volume"] = signed_volume(*s.hull);
  }
  if (s.stage >= Stage::Net && s.net) {
    stages["net"]["vertices"] = s.net->V.size();
    stages["net"]["faces"] = s.net->F.size();
    stages["net"]["levels"] = s.net_stats.levels;
    stages["net"]["min_angle_deg"] = s.net_stats.min_angle_deg;
    stages["net"]["source"] = s.shell ? "shell" : "hull";
    if (s.shell) {
      stages["net"]["shell_faces"] = s.shell->F.size();
      stages["net"]["shell_cells"] = {s.shell_stats.nx, s.shell_stats.ny, s.shell_stats.nz};
    }
  }
  if (s.stage >= Stage::Contract) {
    json& c = stages["contract"];
    c["iterations"] = s.contract.iteration;
    c["start_energy"] = s.contract.start_energy;
    c["energy"] = s.contract.energy;
    c["seconds"] = contract_seconds;
    c["converged"] = s.contract.converged;
    c["record"] = iterations;
  }
  if (s.stage == Stage::Cage && s.cage) {
    stages["cage"]["vertices"] = s.cage->V.size();
    stages["cage"]["faces"] = s.cage->F.size();
    stages["cage"]["volume"] = signed_volume(*s.cage);
    stages["cage"]["collapses"] = s.decimate_stats.collapses;
    stages["cage"]["flips"] = s.flip_stats.flips;
  }
  j["stages"] = stages;
  double total = 0;
  for (size_t i = 1; i <= pipeline.cursor(); ++i) total += pipeline.report(i).seconds;
  j["seconds"] = total;
  return j;
}

}  // namespace autocage
