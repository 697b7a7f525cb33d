// The report: one entry per stage reached, in pipeline order, from the states and step reports of
// the history up to the cursor. A stage of several steps (contract, decimate, settle) is one
// entry: its time is their sum, its figures those of its last state.
#include "core/report.h"

#include <cstdio>

#include "core/options.h"

namespace autocage {

namespace {

using nlohmann::json;

// Faces and vertices of what a stage made, as of `s`.
std::pair<size_t, size_t> product_size(Stage stage, const PipelineState& s, const Mesh& model) {
  auto of = [](const std::shared_ptr<const Mesh>& m) {
    return m ? std::make_pair(m->F.size(), m->V.size()) : std::make_pair<size_t, size_t>(0, 0);
  };
  switch (stage) {
    case Stage::Model:
      return {model.F.size(), model.V.size()};
    case Stage::Bv:
      return {12, 8};
    case Stage::Tree:
      return {s.tree ? 12 * s.tree->leaves.size() : 0, s.tree ? 8 * s.tree->leaves.size() : 0};
    case Stage::Hull:
      return of(s.hull);
    case Stage::Shell:
      return of(s.shell);
    case Stage::Net:
      return of(s.net);
    default:
      return of(s.cage);
  }
}

json iteration_record(const StepReport& r) {
  return {{"iteration", r.iteration}, {"energy", r.energy},     {"moved", r.moved},
          {"rejected", r.rejected},   {"max_move", r.max_move}, {"step", r.step},
          {"seconds", r.seconds}};
}

std::string contraction_summary(const char* stage, const ContractState& c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s: %d iterations, E %.6g -> %.6g%s", stage, c.iteration,
                c.start_energy, c.energy, c.converged ? "" : " (not converged)");
  return buf;
}

// One line for a whole stage that ends with state `s` and report `r`: a contraction's or a
// settle's sums up its iterations, the other stages' last step says it all.
std::string stage_summary(Stage stage, const PipelineState& s, const StepReport& r) {
  if (stage == Stage::Contract) return contraction_summary("contract", s.contract);
  if (stage == Stage::Settle && s.settle.iteration > 0) {
    return contraction_summary("settle", s.settle);
  }
  if (stage == Stage::Decimate && s.box_cage) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "decimate: %d -> %zu faces, %s", s.decimate_from,
                  s.cage->F.size(),
                  s.cage->F.size() >= static_cast<size_t>(kBoxFaces)
                      ? "the bounding box split to the budget"
                      : "a polyhedron around the bounding box");
    return buf;
  }
  if (stage == Stage::Decimate && s.decimate_stats.collapses > 0) {
    char buf[200];
    std::snprintf(
        buf, sizeof buf, "decimate: %d -> %zu faces, %d collapses (%d refused)%s", s.decimate_from,
        s.cage->F.size(), s.decimate_stats.collapses, s.decimate_stats.refused,
        s.decimate_splits > 0 ? ", from fewer faces than the budget split 1:4 first" : "");
    return buf;
  }
  return r.summary;
}

// The figures particular to `stage`, as of its last state `s`, into `e`; volumes in the model's
// units (energies and step lengths stay the frame's: they are the contraction's own).
void add_details(const Pipeline& pipeline, Stage stage, const PipelineState& s, json& e) {
  const ModelFrame& frame = pipeline.preparation().frame;
  switch (stage) {
    case Stage::Model:
      e["validation_seconds"] = pipeline.validation_seconds();
      e["bvh_seconds"] = pipeline.bvh_seconds();
      break;
    case Stage::Tree:
      e["nodes"] = s.tree->nodes.size();
      e["leaves"] = s.tree->leaves.size();
      break;
    case Stage::Hull:
      e["volume"] = frame.volume_to_model(signed_volume(*s.hull));
      break;
    case Stage::Shell: {
      const ShellStats& st = s.shell_stats;
      e["cell"] = st.cell;
      e["cells"] = {st.nx, st.ny, st.nz};
      e["solid_cells"] = st.solid_cells;
      e["filled_cells"] = st.filled_cells;
      e["pieces"] = st.components;
      e["handles"] = st.genus;
      e["closing"] = st.closing;
      break;
    }
    case Stage::Net:
      e["source"] = s.shell ? "shell" : "hull";
      e["levels"] = s.net_stats.levels;
      e["min_angle_deg"] = s.net_stats.min_angle_deg;
      break;
    case Stage::Contract:
      e["iterations"] = s.contract.iteration;
      e["start_energy"] = s.contract.start_energy;
      e["energy"] = s.contract.energy;
      e["converged"] = s.contract.converged;
      break;
    case Stage::Decimate:
      e["from_faces"] = s.decimate_from;
      e["splits"] = s.decimate_splits;
      e["collapses"] = s.decimate_stats.collapses;
      e["refused"] = s.decimate_stats.refused;
      e["refused_shape"] = s.decimate_stats.refused_shape;
      e["refused_crossing"] = s.decimate_stats.refused_crossing;
      e["added_volume"] = frame.volume_to_model(s.decimate_stats.added_volume);
      e["bounding_box"] = s.box_cage;
      if (s.model_decimated) {
        const ModelDecimateStats& m = s.model_decimate_stats;
        e["hull_collapses"] = m.hull_collapses;
        e["placements_tried"] = m.attempts;
        e["refused"] = {{"link", m.refused_link},
                        {"shape", m.refused_shape},
                        {"crossing", m.refused_crossing},
                        {"clearance", m.refused_clearance},
                        {"swept", m.refused_swept}};
        e["stuck"] = m.stuck;
        e["unbounded"] = m.unbounded;
      }
      break;
    case Stage::Flip:
      e["flips"] = s.flip_stats.flips;
      e["removed_volume"] = frame.volume_to_model(s.flip_stats.removed_volume);
      break;
    case Stage::Settle:
      e["iterations"] = s.settle.iteration;
      e["energy"] = s.settle.energy;
      break;
    case Stage::Lower:
      e["rounds"] = s.lower_stats.rounds;
      e["splits"] = s.lower_stats.splits;
      e["farthest_before"] = s.lower_stats.before;
      e["farthest_after"] = s.lower_stats.after;
      break;
    case Stage::Cage:
      e["volume"] = frame.volume_to_model(signed_volume(*s.cage));
      if (s.check) e["valid"] = s.check->valid();
      break;
    default:
      break;
  }
}

}  // namespace

std::vector<StageRecord> stage_records(const Pipeline& pipeline, size_t last) {
  std::vector<StageRecord> out;
  for (size_t i = 0; i <= last; ++i) {
    const StepReport& r = pipeline.report(i);
    if (out.empty() || out.back().stage != r.stage) {
      out.emplace_back();
      out.back().stage = r.stage;
      out.back().first = i;
    }
    StageRecord& record = out.back();
    record.last = i;
    record.seconds += r.seconds;
  }
  for (StageRecord& record : out) {
    record.summary =
        stage_summary(record.stage, pipeline.history(record.last), pipeline.report(record.last));
  }
  return out;
}

nlohmann::json pipeline_report(const Pipeline& pipeline) {
  const Mesh& model = pipeline.model();
  json j;
  const ModelFrame& frame = pipeline.preparation().frame;
  j["model"] = {{"vertices", model.V.size()},
                {"faces", model.F.size()},
                {"bbox_diagonal", frame.length_to_model(pipeline.diagonal())}};
  // The pipeline's frame (prepare_model.h): a point p of it is p * scale + offset in the model.
  j["frame"] = {{"scale", frame.scale},
                {"offset", {frame.offset.x(), frame.offset.y(), frame.offset.z()}}};
  j["parameters"] = options_to_json(pipeline.options());
  j["parameters_used"] = options_to_json(pipeline.options(), true);

  json stages = json::array();
  double total = 0;
  for (const StageRecord& record : stage_records(pipeline, pipeline.cursor())) {
    const PipelineState& s = pipeline.history(record.last);
    json e;
    e["name"] = stage_name(record.stage);
    e["seconds"] = record.seconds;
    e["steps"] = record.last - record.first + 1;
    e["summary"] = record.summary;
    const auto [faces, vertices] = product_size(record.stage, s, model);
    e["faces"] = faces;
    e["vertices"] = vertices;
    add_details(pipeline, record.stage, s, e);
    json steps = json::array();
    for (size_t i = record.first; i <= record.last; ++i) {
      const StepReport& r = pipeline.report(i);
      if (r.iteration > 0) steps.push_back(iteration_record(r));
    }
    if (!steps.empty()) e["record"] = steps;
    stages.push_back(e);
    total += record.seconds;
  }
  j["stages"] = stages;
  j["seconds"] = total;
  if (pipeline.state().check) j["check"] = check_to_json(*pipeline.state().check);
  return j;
}

}  // namespace autocage
