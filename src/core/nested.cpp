// Nested cages (nested.h): the pipeline run once per budget, each run's model the cage before it.
// Nothing here adds to the pipeline's guarantees; it only chooses what each run is given, and
// stops at the first level whose check fails, since every coarser level would be built around a
// cage that is not one.
#include "core/nested.h"

#include <cassert>

#include "core/errors.h"
#include "core/options.h"
#include "core/report.h"

namespace autocage {

std::vector<int> parse_face_budgets(const std::string& text) {
  std::vector<int> budgets;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (item.empty()) {
      throw OptionError("faces: '" + text +
                        "' has an empty budget (a list is written 1000,300,100)");
    }
    PipelineOptions scratch;  // the option table checks each budget as it checks one
    set_option(scratch, "faces", item);
    validate_options(scratch);
    budgets.push_back(scratch.faces);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (budgets.size() > 1) {
    for (size_t i = 0; i < budgets.size(); ++i) {
      if (budgets[i] < 1) throw OptionError("faces: a list of budgets takes no 0");
      if (i > 0 && budgets[i] >= budgets[i - 1]) {
        throw OptionError(
            "faces: a list of budgets must be strictly decreasing, finest first "
            "(got " +
            text + ")");
      }
    }
  }
  return budgets;
}

std::string face_budgets_text(const std::vector<int>& budgets) {
  std::string text;
  for (int b : budgets) text += (text.empty() ? "" : ",") + std::to_string(b);
  return text;
}

namespace {

PipelineOptions with_budget(PipelineOptions options, int faces) {
  options.faces = faces;
  return options;
}

// Whether the pipeline is done and its cage may be the next level's model.
bool usable(const Pipeline& p) {
  return p.done() && (!p.state().check || p.state().check->valid());
}

}  // namespace

NestedCages::NestedCages(Mesh model, const PipelineOptions& options, std::vector<int> budgets)
    : budgets_(std::move(budgets)), options_(options) {
  if (budgets_.empty()) throw OptionError("faces: no budget given");
  levels_.push_back(
      std::make_unique<Pipeline>(std::move(model), with_budget(options_, budgets_[0])));
}

StepReport NestedCages::step() {
  Pipeline& p = *levels_.back();
  if (!p.done()) return p.step();
  if (done()) return p.report(p.cursor());
  assert(usable(p));
  levels_.push_back(std::make_unique<Pipeline>(cage(levels_.size() - 1),
                                               with_budget(options_, budgets_[levels_.size()])));
  return levels_.back()->report(0);
}

Mesh NestedCages::cage(size_t i) const {
  const Pipeline& p = level(i);
  assert(p.done() && p.state().cage);
  return p.preparation().frame.to_model(*p.state().cage);
}

std::vector<StepReport> NestedCages::run(const std::function<bool(const StepReport&)>& progress) {
  std::vector<StepReport> reports;
  while (!done()) {
    reports.push_back(step());
    if (progress && !progress(reports.back())) break;
  }
  return reports;
}

bool NestedCages::done() const {
  const Pipeline& p = *levels_.back();
  return p.done() && (levels_.size() == budgets_.size() || !usable(p));
}

std::optional<size_t> NestedCages::failed_level() const {
  const Pipeline& p = *levels_.back();
  if (p.done() && !usable(p)) return levels_.size() - 1;
  return std::nullopt;
}

nlohmann::json level_report(const NestedCages& nested, size_t i) {
  nlohmann::json j = pipeline_report(nested.level(i));
  j["level"] = i + 1;
  j["budget"] = nested.budget(i);
  j["around"] = i == 0 ? std::string("model") : "level " + std::to_string(i);
  return j;
}

nlohmann::json nested_report(const NestedCages& nested) {
  nlohmann::json levels = nlohmann::json::array();
  double seconds = 0;
  for (size_t i = 0; i < nested.levels_started(); ++i) {
    levels.push_back(level_report(nested, i));
    seconds += levels.back()["seconds"].get<double>();
  }
  return {{"levels", levels}, {"seconds", seconds}};
}

}  // namespace autocage
