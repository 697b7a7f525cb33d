// The whole method as a sequence of states a viewer can step, scrub and display, and a test or
// the CLI can run to the end. Every state is cheap to copy: stage products are shared, immutable.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/bv_tree.h"
#include "core/bvh.h"
#include "core/contract.h"
#include "core/decimate.h"
#include "core/flip.h"
#include "core/mesh.h"
#include "core/net.h"
#include "core/shell.h"

namespace autocage {

/// The stages, in order. A state's stage is the last one it completed.
enum class Stage { Model, Bv, Tree, Hull, Net, Contract, Cage };
constexpr int kStageCount = 7;
const char* stage_name(Stage stage);
/// "model", "bv", "tree", "hull", "net", "contract", "cage"; raises OptionError otherwise.
Stage parse_stage(const std::string& name);

/// Where the net that contracts comes from.
enum class NetSource {
  Auto,   // the hull without a face budget, the shell with one
  Hull,   // the paper's: the convex hull of the BV tree's leaves, subdivided and remeshed
  Shell,  // the model's offset shell (shell.h), decimated to a net: it starts in the concavities
};

struct PipelineOptions {
  BvOptions bv;
  BvTreeOptions tree;
  NetSource source = NetSource::Auto;
  NetOptions net;
  ShellOptions shell;
  int shell_faces = 0;  // faces of a net made from the shell (0: 4 x the budget, at least 1200)
  ContractOptions contract;
  bool auto_attraction = true;  // the pull toward the model (contract.attraction) chosen by the
                                // net: kHullAttraction on the hull's, kShellAttraction on the
                                // shell's; false: contract.attraction as set
  bool auto_max_iter = true;    // the contraction's iteration cap (contract.max_iter) chosen by the
                                // net: kSettleIterations on a shell's net that a face budget
                                // decimates afterwards; false: contract.max_iter as set
  DecimateOptions decimate;     // the face budget: applied when the contraction has settled
};

/// The attraction auto_attraction picks. The hull's net starts far out, where the paper's
/// springs do the work; the shell's starts near the model and needs the pull to settle into it.
constexpr double kHullAttraction = 1.0;
constexpr double kShellAttraction = 10.0;

/// The iteration cap auto_max_iter picks for a shell's net that is decimated afterwards. That net
/// starts near the model, and what it gains after its first iterations (vertices sliding along
/// the model) the decimation to the budget undoes: over the seven assets at 300 faces, capping at
/// 20 to 40 iterations left the median volume and Hausdorff distance as they were (20: volume to
/// hull 0.546 and Hausdorff 0.0527 against 0.545 and 0.0527 at 30) and saved about half of the
/// contraction. With the shell at 1.5 times the clearance (ShellOptions::offset) 14 were enough:
/// over the seven assets and five damaged bunnies, 14 iterations from that shell gave volume to
/// hull 0.542 and Hausdorff 0.050 on the assets (medians), 0.050 over all twelve (mean), against
/// 0.539, 0.049 and 0.051 with 20 from a shell at 3 times the clearance, for 0.02 s less. Since the
/// coarse cage settles once, after the flips, 12 are: 0.543, 0.050 and 0.049 against 0.541, 0.050
/// and 0.049 with 14 (10: 0.553 and 0.052), for 0.01 s less on the 23k cow.
constexpr int kSettleIterations = 12;

/// Hull or Shell: what Auto means for these options.
NetSource net_source(const PipelineOptions& options);
/// The contraction's options with the attraction and the iteration cap resolved.
ContractOptions contraction_options(const PipelineOptions& options);
/// The face count a net made from the shell is decimated to.
int shell_net_faces(const PipelineOptions& options);
/// The shell's options as the pipeline uses them: an offset of at least 1.5 x the clearance, and
/// with a face budget N at most N / 24 separate pieces.
ShellOptions shell_options(const PipelineOptions& options);

/// Which stage is the first one a change from `a` to `b` invalidates (kStageCount: none).
Stage first_stage_changed(const PipelineOptions& a, const PipelineOptions& b);

struct PipelineState {
  Stage stage = Stage::Model;
  Box bv;                              // from Stage::Bv
  std::shared_ptr<const BvTree> tree;  // from Stage::Tree
  std::shared_ptr<const Mesh> hull;    // from Stage::Hull (inflated by the clearance)
  std::shared_ptr<const Mesh> shell;   // from Stage::Net, with NetSource::Shell: the shell
  std::shared_ptr<const Mesh> net;     // from Stage::Net: the net before contraction
  std::shared_ptr<const Mesh> cage;    // from Stage::Net: the contracting net, then the cage
  NetStats net_stats;
  ShellStats shell_stats;
  DecimateStats decimate_stats;  // from Stage::Cage
  FlipStats flip_stats;          // from Stage::Cage
  ContractState contract;        // contraction bookkeeping (its .net is not kept here)
};

/// What one step() did.
struct StepReport {
  Stage stage = Stage::Model;  // the stage of the state it produced
  int iteration = 0;           // contraction iteration (0 outside the contraction)
  double energy = 0;           // total energy (contraction and later)
  int moved = 0;               // vertices moved in this iteration
  int rejected = 0;            // moves undone by collision detection
  double max_move = 0;         // largest move, absolute
  double step = 0;             // delta used, absolute
  double seconds = 0;          // wall-clock time of this step
  std::string summary;         // one line for logs ("hull: 52 vertices, 100 faces")
};

class Pipeline {
 public:
  /// Takes the model (validated: non-empty, finite) and builds its BVH.
  explicit Pipeline(Mesh model, PipelineOptions options = {});
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  const Mesh& model() const { return *model_; }
  const TriangleBvh& model_bvh() const { return *bvh_; }
  double diagonal() const { return diagonal_; }
  const PipelineOptions& options() const { return options_; }

  /// Replaces the options; states from the first changed stage on are dropped (the cursor moves
  /// back if it was past them).
  void set_options(const PipelineOptions& options);

  const PipelineState& state() const { return history_[cursor_]; }
  bool done() const { return state().stage == Stage::Cage; }

  /// Advances one unit: a stage, or one contraction iteration. If the cursor is behind the end of
  /// the history it moves forward through it instead of recomputing. At the end it does nothing.
  StepReport step();
  /// Steps until done (or until progress returns false). Returns the reports of the steps made.
  std::vector<StepReport> run(const std::function<bool(const StepReport&)>& progress = {});
  /// Steps until the state's stage is at least `stage`.
  void run_to(Stage stage, const std::function<bool(const StepReport&)>& progress = {});

  /// History: every state made so far, index 0 is the model alone.
  size_t history_size() const { return history_.size(); }
  size_t cursor() const { return cursor_; }
  const PipelineState& history(size_t i) const { return history_.at(i); }
  /// report(i) produced history(i), i >= 1.
  const StepReport& report(size_t i) const { return reports_.at(i); }
  void seek(size_t i);
  bool back();
  void reset();

  /// Changes whenever state() changes: lets a renderer know what to upload again.
  uint64_t revision() const { return revision_; }

 private:
  // `cache`: the contraction cache of `from`, moved out of it (it is read only there).
  PipelineState advance(const PipelineState& from, ContractCache cache, StepReport& report) const;
  // The two ways to make the net (Stage::Net): they fill s's net fields and report.summary.
  Mesh hull_net(PipelineState& s, StepReport& report) const;
  Mesh shell_net(PipelineState& s, StepReport& report) const;

  std::shared_ptr<const Mesh> model_;
  std::unique_ptr<TriangleBvh> bvh_;
  double diagonal_ = 0;
  PipelineOptions options_;
  std::vector<PipelineState> history_;
  std::vector<StepReport> reports_;
  size_t cursor_ = 0;
  uint64_t revision_ = 1;
};

}  // namespace autocage
