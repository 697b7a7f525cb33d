// The whole method as a sequence of states a viewer can step, scrub and display, and a test or
// the CLI can run to the end. Every state is cheap to copy: stage products are shared, immutable.
// The pipeline only sequences the stages; each stage's work is its own unit (bounding_volume.h,
// bv_tree.h, convex_hull.h, shell.h, net.h, contract.h, decimate.h, flip.h, check.h).
#pragma once

#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/bv_tree.h"
#include "core/bvh.h"
#include "core/check.h"
#include "core/contract.h"
#include "core/decimate.h"
#include "core/decimate_to_model.h"
#include "core/flip.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/net.h"
#include "core/prepare_model.h"
#include "core/shell.h"

namespace autocage {

/// The stages, in pipeline order. A state's stage is the last one it completed (or is in, for the
/// stages made of several steps: contract and settle step by iteration, decimate by batches of
/// collapses). Which stages a run goes through depends on its options (stage_path()): the paper's
/// path is model, bv, tree, hull, net, contract, cage; with a face budget the net comes from the
/// offset shell and the contracted net is decimated, flipped and settled (and, with lower_rounds,
/// its farthest faces brought nearer).
enum class Stage {
  Model,
  Bv,
  Tree,
  Hull,
  Shell,
  Net,
  Contract,
  Decimate,
  Flip,
  Settle,
  Lower,
  Cage
};
constexpr int kStageCount = 12;
/// "model", "bv", "tree", "hull", "shell", "net", "contract", "decimate", "flip", "settle",
/// "lower", "cage".
const char* stage_name(Stage stage);
/// The inverse of stage_name; raises OptionError naming the stages otherwise.
Stage parse_stage(const std::string& name);
/// The names of `stages` (default: every stage), comma separated, for messages.
std::string stage_names(const std::vector<Stage>& stages);
std::string stage_names();

/// Where the net that contracts comes from.
enum class NetSource {
  Auto,   // the hull without a face budget, the shell with one
  Hull,   // the paper's: the convex hull of the BV tree's leaves, subdivided and remeshed
  Shell,  // the model's offset shell (shell.h), decimated to a net: it starts in the concavities
};

/// How the face budget is reached.
enum class Decimation {
  Auto,   // model: tighter than hull, better-shaped, in about the same time (bench/README.md)
  Hull,   // progressive hulls (decimate.h): each collapse contains the cage it had; from the
          // contracted net
  Model,  // collapses tested against the model (decimate_to_model.h): they may move inward;
          // from the shell itself when the net would come from the shell
};

/// Everything a run depends on. Each field belongs to the stage it first affects (the option
/// table in options.cpp names it, and drops the states of that stage and after when it changes);
/// the first three are read by several stages.
struct PipelineOptions {
  // Read by several stages.
  // Least cage-model distance, relative to the model's bbox diagonal: the hull is grown by twice
  // it, the shell keeps 1.5 times it, and no contraction move, collapse or flip comes nearer
  // (unset: chosen by the budget, clearance_of()).
  std::optional<double> clearance;
  int faces = 0;               // face budget of the cage (0: the contracted net is the cage)
  double min_angle_deg = kMinAngleDeg;  // no collapse or flip may make a smaller triangle angle

  // Each stage's own, in pipeline order.
  BvOptions bv;
  BvTreeOptions tree;
  NetSource source = NetSource::Auto;  // shell or hull: where the net comes from
  // The shell's offset is at least 1.5 x clearance, and max_components, unset, is chosen by the
  // budget.
  ShellOptions shell;
  std::optional<int> shell_faces;  // the net from the shell (unset: 4 x the budget, >= 1200)
  NetOptions net;                  // the net from the hull
  // Unset attraction and max_iter are chosen by the net (contraction_options()).
  ContractOptions contract;
  Decimation decimation = Decimation::Auto;
  std::optional<int> decimate_batch;  // collapses per step (unset: see `watched`)
  int settle_iterations = 6;          // most iterations of the settle (0: none)
  int lower_rounds = 0;               // rounds of lower_farthest after the settle (0: none)
  bool validate = true;               // the cage stage runs every check of check.h
  bool measure = false;               // and measures the cage's distances to the model
  // Someone follows the run step by step (a viewer, a log of every step). With decimate_batch
  // unset the decimation to the budget then takes about 20 steps, else one: the same cage,
  // without the snapshots in between and the two halves' meetings at each of them.
  bool watched = true;
};

/// The attraction an unset ContractOptions::attraction means. The hull's net starts far out,
/// where the paper's springs do the work; the shell's starts near the model and needs the pull to
/// settle into it. The cage the model-aware decimation makes of the shell, whose settle is its only
/// contraction, sits at its placements' target, a few clearances out: a stronger pull brings its
/// flat parts down.
constexpr double kHullAttraction = 1.0;
constexpr double kShellAttraction = 10.0;
constexpr double kModelDecimationAttraction = 30.0;

/// The iteration cap an unset ContractOptions::max_iter means for a shell's net that a face
/// budget of up to kFineBudget faces decimates afterwards (times budget_scale() above it). That
/// net starts near the model, and what it would gain after its first iterations (vertices sliding
/// along the model) the decimation to the budget undoes; the coarse cage settles again after the
/// flips.
constexpr int kSettleIterations = 12;

/// The clearance an unset PipelineOptions::clearance means up to kFineBudget faces (and with no
/// budget), relative to the diagonal.
constexpr double kClearance = 0.0025;
constexpr int kFineBudget = 300;
/// The most budget_scale() gives, from kFinestBudget faces on.
constexpr double kMaxBudgetScale = 2.0;
constexpr int kFinestBudget =
    static_cast<int>(kFineBudget * kMaxBudgetScale * kMaxBudgetScale + 0.5);
/// How much finer than kFineBudget faces a budget is, in edge length: sqrt(faces / kFineBudget),
/// from 1 (at most kFineBudget faces, or none) to kMaxBudgetScale (kFinestBudget faces or more). A
/// finer cage follows the model more closely, so the clearance that sets how far out it sits
/// shrinks with its edges (kClearance / scale), and the contraction has more iterations to come
/// down to it (kSettleIterations x scale). The cap keeps the clearance well above the contraction's
/// smallest step and its time bounded.
double budget_scale(int faces);
/// The clearance these options mean (the set one, or kClearance / budget_scale(faces)).
double clearance_of(const PipelineOptions& options);

/// Up to this many faces the shell's cells are kShellCell (shell.h) of the diagonal; a finer
/// budget's shrink with its edges, as 1 / sqrt(faces), so that the shell has about as many faces
/// for each face of the budget (at 3000 faces on the bunny, Hausdorff 0.011 against 0.045).
constexpr int kShellBudget = 1000;
/// Where the shell that the budget's cell gives has fewer than this many faces for each face of
/// the budget (parts far apart, each a few cells wide), the cell is halved until it has them, or
/// the grid would be too fine.
constexpr int kShellFacesPerFace = 2;
/// The shell's cell these options mean: the set one, or kShellCell x sqrt(kShellBudget / faces)
/// above kShellBudget faces (no finer than kFinestShellCell). The pipeline's shell may be coarser
/// (the grid's limit) or finer (kShellFacesPerFace); its stats say which (ShellStats::cell).
double shell_cell_of(const PipelineOptions& options);

/// Hull or Shell: what Auto means for these options.
NetSource net_source(const PipelineOptions& options);
/// Hull or Model: what Auto means for these options.
Decimation decimation_of(const PipelineOptions& options);
/// The stages a run with these options goes through, in order (from Stage::Model to Stage::Cage).
std::vector<Stage> stage_path(const PipelineOptions& options);
/// Whether `stage` is one of the paper's (model, bv, tree, hull, and net, contract and cage on the
/// hull's net) rather than ours (the shell, its net, and the stages that meet a face budget).
bool is_paper_stage(Stage stage, const PipelineOptions& options);

/// The contraction's options with the attraction and the iteration cap resolved.
ContractOptions contraction_options(const PipelineOptions& options);
/// The settle's: the contraction's with a cap of settle_iterations and half the step.
ContractOptions settle_options(const PipelineOptions& options);
/// The face count a net made from the shell is decimated to.
int shell_net_faces(const PipelineOptions& options);
/// The shell's options as the pipeline uses them: an offset of at least 1.5 x the clearance, and
/// with a face budget N at most N / 24 separate pieces.
ShellOptions shell_options(const PipelineOptions& options);
/// The decimations' options toward `faces` faces.
DecimateOptions decimate_options(const PipelineOptions& options, int faces);
/// How far beyond any of the hull's face planes (Stage::Hull; relative to the diagonal) the hull
/// decimation to the budget may put a new vertex. The hull holds the model, so a vertex far
/// beyond it is a spike that no cage needs; a little beyond is where the least added volume
/// often lies.
constexpr double kHullMargin = 0.1;
/// The hull decimation's options toward the budget, for cage `from` of a run whose hull is `hull`
/// (none: no bound) and whose diagonal is `diagonal`: new vertices kept to the hull's face planes
/// moved out by kHullMargin (containing_planes).
DecimateOptions budget_decimate_options(const PipelineOptions& options, const Mesh* hull,
                                        const Mesh& from, double diagonal);
/// The model-aware decimation's options toward the budget.
ModelDecimateOptions model_decimate_options(const PipelineOptions& options);
/// Whether the model-aware decimation starts from the shell itself (no net, no contraction).
bool decimates_the_shell(const PipelineOptions& options);
/// The most collapses a decimate step makes (decimate_batch's range).
constexpr int kMaxDecimateBatch = 1000000;

/// The collapses per decimate step: decimate_batch, or for `collapses` in all about 20 steps
/// (PipelineOptions::watched), or all of them at once.
int decimate_batch(const PipelineOptions& options, int collapses);

/// How many of the decimation's next collapses a state keeps (PipelineState::next_collapses).
constexpr int kShownCollapses = 16;

struct PipelineState {
  Stage stage = Stage::Model;
  Box bv;                              // from Stage::Bv
  std::shared_ptr<const BvTree> tree;  // from Stage::Tree
  std::shared_ptr<const Mesh> hull;    // from Stage::Hull (inflated by the clearance)
  std::shared_ptr<const Mesh> shell;   // from Stage::Shell: the voxel solid's boundary
  ShellStats shell_stats;
  std::shared_ptr<const ShellCells> shell_cells;  // from Stage::Shell: the cells it was made of
  std::shared_ptr<const Mesh> net;                // from Stage::Net: the net before contraction
  NetStats net_stats;
  // From Stage::Net: the contracting net, then the decimated, flipped and settled cage.
  std::shared_ptr<const Mesh> cage;
  // The distances (absolute) from the cage's vertices to the model, when the step that made the
  // cage found them (a contraction with attraction does); null otherwise.
  std::shared_ptr<const std::vector<double>> cage_distances;
  ContractState contract;        // Stage::Contract's bookkeeping (its net and cache not kept)
  DecimateStats decimate_stats;  // Stage::Decimate's so far (the collapses of either decimation)
  ModelDecimateStats model_decimate_stats;  // and the model-aware one's own figures
  // The model-aware decimation made the collapses, or those after the progressive hull's where
  // that one stopped above the budget.
  bool model_decimated = false;
  // The cage is the model's box (grown like the hull) split to the budget's faces, for the settle
  // to bring in: every decimation stopped above the budget, or the box is tighter than the
  // decimated cage (a budget of a dozen faces around a spread-out model; Pipeline::box_is_tighter).
  bool box_cage = false;
  int decimate_from = 0;                    // faces before the decimation
  // Times the cage was split 1:4 before the decimation, having fewer faces than the budget (a
  // shell on a coarse grid, a hull's net); decimate_from counts the split cage's.
  int decimate_splits = 0;
  // Stage::Decimate: the next collapses the decimation will try (either decimation's
  // next_collapses, at most kShownCollapses), for a viewer to show.
  std::shared_ptr<const std::vector<QueuedCollapse>> next_collapses;
  FlipStats flip_stats;    // Stage::Flip
  ContractState settle;    // Stage::Settle's bookkeeping (its net and cache not kept)
  LowerStats lower_stats;  // Stage::Lower
  std::shared_ptr<const CageCheck> check;  // Stage::Cage, when validated
};

/// A contraction as it goes on from a state: what contract_step and explain_vertex take.
struct ContractionAt {
  ContractState state;      // its net holds the positions; no cache
  ContractOptions options;  // the contraction's or the settle's
};

/// What one step() did.
struct StepReport {
  Stage stage = Stage::Model;  // the stage of the state it produced
  int iteration = 0;           // contraction or settle iteration (0 elsewhere)
  double energy = 0;           // total energy (contraction and settle)
  int moved = 0;               // vertices moved in this iteration
  int rejected = 0;            // moves undone by collision detection
  double max_move = 0;         // largest move, absolute
  double step = 0;             // delta used, absolute
  int collapses = 0;           // edge collapses made by this decimate step
  double seconds = 0;          // wall-clock time of this step
  std::string summary;         // one line for logs ("hull: 52 vertices, 100 faces")
};

class Pipeline {
 public:
  /// Takes the model, prepared (prepare_model.h: its surface once, in its frame; InputError for a
  /// model it cannot use), and builds its BVH; the first report (history 0, Stage::Model) says
  /// what that took. Every state, and model(), is in preparation().frame: its to_model() gives
  /// the model's units (the identity for models of ordinary size and place).
  explicit Pipeline(Mesh model, PipelineOptions options = {});
  /// The same for a model prepared already.
  explicit Pipeline(PreparedModel model, PipelineOptions options = {});
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;
  ~Pipeline();

  const Mesh& model() const { return *model_; }
  /// What preparing the model dropped, and the frame of the model and of every state.
  const ModelPreparation& preparation() const { return preparation_; }
  const TriangleBvh& model_bvh() const { return *bvh_; }
  /// What taking the model cost: preparing and checking it, and building its BVH
  /// (report(0).seconds is both).
  double validation_seconds() const { return validation_seconds_; }
  double bvh_seconds() const { return bvh_seconds_; }
  double diagonal() const { return diagonal_; }
  const PipelineOptions& options() const { return options_; }

  /// Replaces the options; states from the first changed stage on are dropped (the cursor moves
  /// back if it was past them).
  void set_options(const PipelineOptions& options);

  const PipelineState& state() const { return history_[cursor_]; }
  bool done() const { return state().stage == Stage::Cage; }

  /// Advances one unit: a stage, one contraction or settle iteration, or one batch of collapses.
  /// If the cursor is behind the end of the history it moves forward through it instead of
  /// recomputing. At the end it does nothing.
  StepReport step();
  /// Steps until done (or until progress returns false). Returns the reports of the steps made.
  std::vector<StepReport> run(const std::function<bool(const StepReport&)>& progress = {});
  /// Steps until the state's stage is at least `stage` (or done, if the run does not go through
  /// `stage`).
  void run_to(Stage stage, const std::function<bool(const StepReport&)>& progress = {});

  /// History: every state made so far, index 0 is the model alone.
  size_t history_size() const { return history_.size(); }
  size_t cursor() const { return cursor_; }
  const PipelineState& history(size_t i) const { return history_.at(i); }
  /// report(i) produced history(i); report(0) is the model's (validation and BVH).
  const StepReport& report(size_t i) const { return reports_.at(i); }
  /// The contraction that goes on from history(i), to explain its next iteration with: the
  /// contraction's from the net to its last iteration, the settle's from the flips on; nullopt for
  /// the other states and where the settle does not run. contraction_at(i - 1) is what made
  /// history(i) when report(i).iteration > 0.
  std::optional<ContractionAt> contraction_at(size_t i) const;
  /// The distances (absolute) from the vertices of history(i)'s cage to the model: the state's
  /// own (PipelineState::cage_distances) when it has them, else measured; null with no cage.
  std::shared_ptr<const std::vector<double>> cage_distances(size_t i) const;
  void seek(size_t i);
  bool back();
  void reset();

  /// Changes whenever state() changes: lets a renderer know what to upload again.
  uint64_t revision() const { return revision_; }

 private:
  // The work in progress behind the newest state: reused, never part of a state (an empty one is
  // always correct but for a decimation, which a state in its middle always has).
  struct Work {
    ContractCache contract, settle;
    std::unique_ptr<CageDecimation> decimation;
    std::unique_ptr<ModelDecimation> model_decimation;
    DecimateStats hull_decimate_stats;  // the progressive hull's, when the model-aware one goes on
    // Which decimation runs. One that stops above the budget hands over to the next of these;
    // the last is the model's bounding box split to the budget.
    enum class Phase { Hull, ModelFromCage, ModelFromShell, Box } phase = Phase::Hull;
    bool decimating() const {
      return (decimation && !decimation->done()) || (model_decimation && !model_decimation->done());
    }
  };
  PipelineState advance(const PipelineState& from, StepReport& report);
  // The stages; each fills s and report.summary.
  void make_bv(PipelineState& s, StepReport& report) const;
  void make_tree(PipelineState& s, StepReport& report) const;
  void make_hull(PipelineState& s, StepReport& report) const;
  void make_shell(PipelineState& s, StepReport& report) const;
  void make_net(PipelineState& s, StepReport& report);
  void contract_once(PipelineState& s, StepReport& report);
  void decimate_once(PipelineState& s, StepReport& report);
  // What the hull grows by beyond the leaf boxes (and the box, the decimation's last resort):
  // twice the clearance, absolute.
  double hull_growth() const;
  using DecimationPhase = Work::Phase;
  // Where the decimation stopped above the budget, starts the next one (Work::Phase).
  void hand_over(PipelineState& s);
  // The box cage's faces: the budget, made even; 0 below kBoxFaces (no box then).
  int box_faces() const;
  // Below kBoxFaces, the faces of the polyhedron around the box that stands for it (the budget,
  // made even, from kFewestCageFaces; 0: the budget is not below kBoxFaces).
  int enclosing_faces() const;
  // The model's box, as the hull grows it.
  Box grown_box(const PipelineState& s) const;
  // That box, split to box_faces(), becomes the cage (Phase::Box).
  void take_box(PipelineState& s);
  // Is that box tighter than the cage the decimation reached the budget with: less volume, and
  // its corners no further from the model than the cage's farthest vertex?
  bool box_is_tighter(const PipelineState& s) const;
  void start_model_decimation(PipelineState& s, const Mesh& from, DecimationPhase phase);
  void flip(PipelineState& s, StepReport& report) const;
  void lower(PipelineState& s, StepReport& report) const;
  // The cage a decimation starts from: `cage`, or if it has fewer faces than the budget (a shell
  // on a coarse grid, a hull's net), `cage` split 1:4 at its edges' midpoints until it has as
  // many (the same surface, so as valid) for the decimation to bring back to the budget; sets
  // s.decimate_from and s.decimate_splits.
  Mesh split_to_budget(const Mesh& cage, PipelineState& s) const;
  void settle_once(PipelineState& s, StepReport& report);
  void make_cage(PipelineState& s, StepReport& report);
  Mesh hull_net(PipelineState& s, std::string& summary) const;
  Mesh shell_net(PipelineState& s, std::string& summary) const;

  void take_model(PreparedModel model);

  std::shared_ptr<const Mesh> model_;
  ModelPreparation preparation_;
  std::unique_ptr<TriangleBvh> bvh_;
  double diagonal_ = 0;
  double validation_seconds_ = 0, bvh_seconds_ = 0;
  PipelineOptions options_;
  std::vector<PipelineState> history_;
  std::vector<StepReport> reports_;
  size_t cursor_ = 0;
  uint64_t revision_ = 1;
  Work work_;
  // What the check's volume figures need of the model (model_volumes): made on a thread of its
  // own from the first step on, beside the stages, which leave a core idle at times.
  std::shared_future<ModelVolumes> model_volumes_;
};

}  // namespace autocage
