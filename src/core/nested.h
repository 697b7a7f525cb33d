// Nested cages: one cage per face budget, finest first, each strictly around the one before it
// and so around the model. A level is a whole run of the pipeline whose model is the finer
// level's cage (the finest level's is the model itself): the pipeline keeps its cage clear of
// whatever it is given as the model, and its cage stage checks the cage against it, so a level's
// check is the check of a cage of the finer cage. Enclosure carries over: a closed cage that
// strictly encloses a closed cage that strictly encloses the model encloses the model.
//
// Lengths (the clearance, the shell's cell, the step) are relative to the bounding-box diagonal of
// each level's own model, the finer cage, a little larger than the model's.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/pipeline.h"

namespace autocage {

/// The face budgets of "300" or "1000,300,100": each a value of the `faces` option. A list of
/// more than one must be strictly decreasing (finest first) and each budget at least 1. Raises
/// OptionError("faces: ...") saying what is allowed.
std::vector<int> parse_face_budgets(const std::string& text);
/// The budgets as parse_face_budgets writes them: "1000,300,100".
std::string face_budgets_text(const std::vector<int>& budgets);

/// The levels of a nested run, made one pipeline step at a time (the viewer can step it; the CLI
/// and the module run it to the end). Level i's pipeline has the options given, but for its face
/// budget, budgets[i].
class NestedCages {
 public:
  /// `budgets` as parse_face_budgets returns them; `options` validated (validate_options). The
  /// first level's pipeline is made here (the model's BVH): its report(0) says what that took.
  NestedCages(Mesh model, const PipelineOptions& options, std::vector<int> budgets);

  /// How many levels a full run makes, and the budget of level i.
  size_t level_count() const { return budgets_.size(); }
  int budget(size_t i) const { return budgets_.at(i); }
  /// The levels started so far (1 to level_count()); level(i) is the pipeline of level i, its
  /// model the cage of level i - 1 (level 0's: the model).
  size_t levels_started() const { return levels_.size(); }
  const Pipeline& level(size_t i) const { return *levels_.at(i); }
  /// Level i's cage in the model's units (each level's pipeline works in its own frame), once
  /// that level is done.
  Mesh cage(size_t i) const;
  /// The level the next step works on: the last started.
  size_t current() const { return levels_.size() - 1; }

  /// One unit of work: a step of the current level's pipeline or, once that level is done and its
  /// cage passed its check (or was not checked), the next level's start on that cage (its report
  /// is the new pipeline's report(0), Stage::Model). At the end it does nothing.
  StepReport step();
  /// Steps until done (or until progress returns false). Returns the reports of the steps made.
  std::vector<StepReport> run(const std::function<bool(const StepReport&)>& progress = {});
  /// Every level made, or one failed its check (the levels after it are not made).
  bool done() const;
  /// The first level whose cage failed its check, if one did.
  std::optional<size_t> failed_level() const;

 private:
  std::vector<int> budgets_;
  PipelineOptions options_;
  std::vector<std::unique_ptr<Pipeline>> levels_;
};

/// The report of every level started, finest first: {"levels": [...], "seconds": total}, each
/// level pipeline_report() of its pipeline with "level" (from 1), "budget" and "around" ("model"
/// or "level N").
nlohmann::json nested_report(const NestedCages& nested);
/// The report of level i alone, as it appears in nested_report's "levels".
nlohmann::json level_report(const NestedCages& nested, size_t i);

}  // namespace autocage
