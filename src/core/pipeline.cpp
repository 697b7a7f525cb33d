// The pipeline: the stages of Kanaya et al., and ours, as a history of immutable states. step()
// computes the next state from the newest one; the history lets a viewer go back and scrub, and
// stepping forward again replays it instead of recomputing (every stage is deterministic). The
// work that carries over from one step to the next (the contraction's caches, a decimation in
// progress) belongs to the newest state and lives beside the history, not in it.
#include "core/pipeline.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

#include "core/convex_hull.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/options.h"

namespace autocage {

namespace {

constexpr const char* kStageNames[kStageCount] = {"model", "bv",     "tree",     "hull",
                                                  "shell", "net",    "contract", "decimate",
                                                  "flip",  "settle", "lower",    "cage"};

// The decimate stage takes about this many steps when decimate_batch is unset and the run is
// watched.
constexpr int kDecimateSteps = 20;

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The distances of `mesh`'s vertices to the model, when the contraction's cache holds them for
// exactly these positions (it keeps every vertex's closest model point when it attracts).
std::shared_ptr<const std::vector<double>> known_distances(const ContractCache& cache,
                                                           const Mesh& mesh) {
  if (cache.closest_sq.size() != mesh.V.size() || cache.at != mesh.V) return nullptr;
  auto d = std::make_shared<std::vector<double>>(cache.closest_sq.size());
  for (size_t i = 0; i < d->size(); ++i) (*d)[i] = std::sqrt(cache.closest_sq[i]);
  return d;
}

std::string iteration_summary(const char* stage, int iteration, const ContractStepResult& r,
                              double step) {
  return format("%s %d: E %.6g, moved %d, blocked %d, undone %d, step %.3g%s", stage, iteration,
                r.energy, r.moved, r.blocked, r.rejected, step, r.halved ? " (halved)" : "");
}

}  // namespace

const char* stage_name(Stage stage) { return kStageNames[static_cast<int>(stage)]; }

std::string stage_names(const std::vector<Stage>& stages) {
  std::string names;
  for (Stage s : stages) names += (names.empty() ? "" : ", ") + std::string(stage_name(s));
  return names;
}

std::string stage_names() {
  std::vector<Stage> all;
  for (int i = 0; i < kStageCount; ++i) all.push_back(static_cast<Stage>(i));
  return stage_names(all);
}

Stage parse_stage(const std::string& name) {
  for (int i = 0; i < kStageCount; ++i) {
    if (name == kStageNames[i]) return static_cast<Stage>(i);
  }
  throw OptionError("unknown stage '" + name + "' (stages: " + stage_names() + ")");
}

NetSource net_source(const PipelineOptions& options) {
  if (options.source != NetSource::Auto) return options.source;
  return options.faces > 0 ? NetSource::Shell : NetSource::Hull;
}

Decimation decimation_of(const PipelineOptions& options) {
  if (options.decimation != Decimation::Auto) return options.decimation;
  return Decimation::Model;
}

bool decimates_the_shell(const PipelineOptions& options) {
  return decimation_of(options) == Decimation::Model && options.faces > 0 &&
         net_source(options) == NetSource::Shell;
}

std::vector<Stage> stage_path(const PipelineOptions& options) {
  std::vector<Stage> path = {Stage::Model, Stage::Bv, Stage::Tree, Stage::Hull};
  if (net_source(options) == NetSource::Shell) path.push_back(Stage::Shell);
  if (!decimates_the_shell(options)) {
    path.push_back(Stage::Net);
    path.push_back(Stage::Contract);
  }
  if (options.faces > 0) {
    path.push_back(Stage::Decimate);
    path.push_back(Stage::Flip);
    path.push_back(Stage::Settle);
    if (options.lower_rounds > 0) path.push_back(Stage::Lower);
  }
  path.push_back(Stage::Cage);
  return path;
}

bool is_paper_stage(Stage stage, const PipelineOptions& options) {
  switch (stage) {
    case Stage::Model:
    case Stage::Bv:
    case Stage::Tree:
    case Stage::Hull:
      return true;
    case Stage::Net:
    case Stage::Contract:
      return net_source(options) == NetSource::Hull;
    case Stage::Cage:
      return net_source(options) == NetSource::Hull && options.faces == 0;
    case Stage::Shell:
    case Stage::Decimate:
    case Stage::Flip:
    case Stage::Settle:
    case Stage::Lower:
      return false;
  }
  return false;
}

double budget_scale(int faces) {
  return std::clamp(std::sqrt(static_cast<double>(faces) / kFineBudget), 1.0, kMaxBudgetScale);
}

double clearance_of(const PipelineOptions& options) {
  return options.clearance ? *options.clearance : kClearance / budget_scale(options.faces);
}

ContractOptions contraction_options(const PipelineOptions& options) {
  ContractOptions c = options.contract;
  const bool shell = net_source(options) == NetSource::Shell;
  if (!c.attraction) {
    c.attraction = decimates_the_shell(options) ? kModelDecimationAttraction
                   : shell                      ? kShellAttraction
                                                : kHullAttraction;
  }
  if (!c.max_iter) {
    c.max_iter =
        shell && options.faces > 0
            ? static_cast<int>(std::lround(kSettleIterations * budget_scale(options.faces)))
            : kDefaultMaxIter;
  }
  return c;
}

ContractOptions settle_options(const PipelineOptions& options) {
  ContractOptions c = contraction_options(options);
  c.max_iter = options.settle_iterations;
  c.step = std::max(c.min_step, 0.5 * c.step);
  // The model-aware decimation's cage has no sliver; settling keeps it so.
  if (decimation_of(options) == Decimation::Model) c.min_angle_deg = options.min_angle_deg;
  return c;
}

int shell_net_faces(const PipelineOptions& options) {
  if (options.shell_faces && *options.shell_faces > 0) return *options.shell_faces;
  return std::max(1200, 4 * options.faces);
}

double shell_cell_of(const PipelineOptions& options) {
  if (options.shell.cell) return *options.shell.cell;
  const double scale = options.faces > kShellBudget
                           ? std::sqrt(static_cast<double>(kShellBudget) / options.faces)
                           : 1.0;
  return std::max(kFinestShellCell, kShellCell * scale);
}

ShellOptions shell_options(const PipelineOptions& options) {
  ShellOptions so = options.shell;
  so.cell = shell_cell_of(options);
  // The shell keeps more than the clearance from the model, so the net starts valid.
  so.offset = std::max(so.offset, 1.5 * clearance_of(options));
  // About two dozen faces per piece at least: pieces beyond that are joined.
  if (!so.max_components)
    so.max_components = options.faces > 0 ? std::max(1, options.faces / 24) : 0;
  return so;
}

DecimateOptions decimate_options(const PipelineOptions& options, int faces) {
  DecimateOptions d;
  d.faces = faces;
  d.min_angle_deg = options.min_angle_deg;
  return d;
}

DecimateOptions budget_decimate_options(const PipelineOptions& options, const Mesh* hull,
                                        const Mesh& from, double diagonal) {
  DecimateOptions d = decimate_options(options, options.faces);
  if (hull) d.bound = containing_planes(*hull, from, kHullMargin * diagonal);
  return d;
}

ModelDecimateOptions model_decimate_options(const PipelineOptions& options) {
  ModelDecimateOptions m;
  m.faces = options.faces;
  m.clearance = clearance_of(options);
  m.min_angle_deg = options.min_angle_deg;
  return m;
}

int decimate_batch(const PipelineOptions& options, int collapses) {
  if (options.decimate_batch && *options.decimate_batch > 0) return *options.decimate_batch;
  if (!options.watched) return kMaxDecimateBatch;
  return std::max(1, (collapses + kDecimateSteps - 1) / kDecimateSteps);
}

Pipeline::Pipeline(Mesh model, PipelineOptions options) : options_(std::move(options)) {
  const auto t0 = std::chrono::steady_clock::now();
  PreparedModel prepared = prepare_model(std::move(model));
  validation_seconds_ = seconds_since(t0);
  take_model(std::move(prepared));
}

Pipeline::Pipeline(PreparedModel model, PipelineOptions options) : options_(std::move(options)) {
  take_model(std::move(model));
}

void Pipeline::take_model(PreparedModel model) {
  const auto t0 = std::chrono::steady_clock::now();
  preparation_ = model.preparation;
  model_ = std::make_shared<const Mesh>(std::move(model.mesh));
  bvh_ = std::make_unique<TriangleBvh>(*model_);
  diagonal_ = bounding_box(model_->V).diagonal();
  bvh_seconds_ = seconds_since(t0);
  reset();
}

Pipeline::~Pipeline() {
  // The hull's volume may still be in the making: it reads the model.
  if (model_volumes_.valid()) model_volumes_.wait();
}

void Pipeline::reset() {
  history_.assign(1, PipelineState{});
  StepReport start;
  start.summary = format("model: %zu vertices, %zu faces", model_->V.size(), model_->F.size());
  start.seconds = validation_seconds_ + bvh_seconds_;
  reports_.assign(1, start);
  cursor_ = 0;
  work_ = Work{};
  ++revision_;
}

void Pipeline::set_options(const PipelineOptions& options) {
  const Stage first = first_stage_changed(options_, options);
  options_ = options;
  if (static_cast<int>(first) >= kStageCount) return;
  // Keep the states that completed a stage before `first`.
  size_t keep = 0;
  while (keep < history_.size() && history_[keep].stage < first) ++keep;
  keep = std::max<size_t>(keep, 1);
  if (keep < history_.size()) {
    history_.resize(keep);
    reports_.resize(keep);
    work_ = Work{};  // it belonged to a state that is gone
    if (cursor_ >= keep) cursor_ = keep - 1;
    ++revision_;
  }
}

StepReport Pipeline::step() {
  if (cursor_ + 1 < history_.size()) {
    ++cursor_;
    ++revision_;
    return reports_[cursor_];
  }
  if (done()) return reports_[cursor_];
  StepReport report;
  const auto t0 = std::chrono::steady_clock::now();
  PipelineState next = advance(history_[cursor_], report);
  report.seconds = seconds_since(t0);
  report.stage = next.stage;
  history_.push_back(std::move(next));
  reports_.push_back(report);
  cursor_ = history_.size() - 1;
  ++revision_;
  return report;
}

std::vector<StepReport> Pipeline::run(const std::function<bool(const StepReport&)>& progress) {
  std::vector<StepReport> out;
  while (!done()) {
    out.push_back(step());
    if (progress && !progress(out.back())) break;
  }
  return out;
}

void Pipeline::run_to(Stage stage, const std::function<bool(const StepReport&)>& progress) {
  while (state().stage < stage && !done()) {
    const StepReport& r = step();
    if (progress && !progress(r)) break;
  }
}

std::optional<ContractionAt> Pipeline::contraction_at(size_t i) const {
  const PipelineState& s = history_.at(i);
  if (!s.cage) return std::nullopt;
  ContractionAt c;
  switch (s.stage) {
    case Stage::Net:
    case Stage::Contract:
      c.state = s.contract;
      c.options = contraction_options(options_);
      break;
    case Stage::Flip:
      // The settle that follows starts here (settle_once).
      if (options_.settle_iterations <= 0 ||
          (s.decimate_from <= options_.faces && s.flip_stats.flips == 0)) {
        return std::nullopt;
      }
      c.options = settle_options(options_);
      c.state = contract_begin(*s.cage, *bvh_, c.options, diagonal_, clearance_of(options_));
      c.state.cache = ContractCache{};
      break;
    case Stage::Settle:
      if (!s.settle.topology) return std::nullopt;
      c.state = s.settle;
      c.options = settle_options(options_);
      break;
    default:
      return std::nullopt;
  }
  if (!c.state.topology || c.state.topology->neighbours.size() != s.cage->V.size()) {
    return std::nullopt;
  }
  c.state.net = *s.cage;
  return c;
}

std::shared_ptr<const std::vector<double>> Pipeline::cage_distances(size_t i) const {
  const PipelineState& s = history_.at(i);
  if (!s.cage) return nullptr;
  if (s.cage_distances) return s.cage_distances;
  const std::vector<Vec3>& V = s.cage->V;
  auto d = std::make_shared<std::vector<double>>(V.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (long v = 0; v < static_cast<long>(V.size()); ++v) {
    (*d)[v] = std::sqrt(bvh_->closest_point(V[v]).distance_sq);
  }
  return d;
}

void Pipeline::seek(size_t i) {
  if (i >= history_.size()) i = history_.size() - 1;
  if (i != cursor_) {
    cursor_ = i;
    ++revision_;
  }
}

bool Pipeline::back() {
  if (cursor_ == 0) return false;
  --cursor_;
  ++revision_;
  return true;
}

PipelineState Pipeline::advance(const PipelineState& from, StepReport& report) {
  PipelineState s = from;
  if (options_.validate && !model_volumes_.valid()) {
    model_volumes_ =
        std::async(std::launch::async, [model = model_] { return model_volumes(*model); }).share();
  }
  switch (from.stage) {
    case Stage::Model:
      make_bv(s, report);
      break;
    case Stage::Bv:
      make_tree(s, report);
      break;
    case Stage::Tree:
      make_hull(s, report);
      break;
    case Stage::Hull:
      if (net_source(options_) == NetSource::Shell) {
        make_shell(s, report);
      } else {
        make_net(s, report);
      }
      break;
    case Stage::Shell:
      if (decimates_the_shell(options_)) {
        decimate_once(s, report);
      } else {
        make_net(s, report);
      }
      break;
    case Stage::Net:
      contract_once(s, report);
      break;
    case Stage::Contract:
      if (!from.contract.converged) {
        contract_once(s, report);
      } else if (options_.faces > 0) {
        decimate_once(s, report);
      } else {
        make_cage(s, report);
      }
      break;
    case Stage::Decimate:
      if (work_.decimating()) {
        decimate_once(s, report);
      } else {
        flip(s, report);
      }
      break;
    case Stage::Flip:
      settle_once(s, report);
      break;
    case Stage::Settle:
      if (!from.settle.converged) {
        settle_once(s, report);
      } else if (options_.lower_rounds > 0) {
        lower(s, report);
      } else {
        make_cage(s, report);
      }
      break;
    case Stage::Lower:
      make_cage(s, report);
      break;
    case Stage::Cage:
      break;
  }
  return s;
}

void Pipeline::make_bv(PipelineState& s, StepReport& report) const {
  s.bv = fit_box(model_->V, {}, options_.bv.type);
  s.stage = Stage::Bv;
  const ModelFrame& frame = preparation_.frame;
  report.summary = format("bv: %s, extents %.4g x %.4g x %.4g",
                          options_.bv.type == BvType::Aabb ? "AABB" : "OBB",
                          frame.length_to_model(2 * s.bv.half.x()),
                          frame.length_to_model(2 * s.bv.half.y()),
                          frame.length_to_model(2 * s.bv.half.z()));
}

void Pipeline::make_tree(PipelineState& s, StepReport& report) const {
  s.tree = std::make_shared<const BvTree>(build_bv_tree(model_->V, options_.bv, options_.tree));
  s.stage = Stage::Tree;
  report.summary =
      format("tree: split %s, %zu nodes, %zu leaves", options_.tree.split.str().c_str(),
             s.tree->nodes.size(), s.tree->leaves.size());
}

void Pipeline::make_hull(PipelineState& s, StepReport& report) const {
  s.hull = std::make_shared<const Mesh>(leaf_hull(*s.tree, hull_growth()));
  s.stage = Stage::Hull;
  report.summary = format("hull: %zu vertices, %zu faces, volume %.4g", s.hull->V.size(),
                          s.hull->F.size(),
                          preparation_.frame.volume_to_model(signed_volume(*s.hull)));
}

namespace {

// The shell for these options. A cell the budget chose (unset) is made coarser where the grid
// would be too fine, then halved while the shell has fewer than kShellFacesPerFace x the budget's
// faces and the grid allows; a set cell is taken as it is.
Mesh budget_shell(const TriangleBvh& bvh, double diagonal, const PipelineOptions& options,
                  ShellStats* stats, ShellCells* cells) {
  ShellOptions so = shell_options(options);
  if (options.shell.cell) return offset_shell(bvh, diagonal, so, stats, cells);
  while (*so.cell < 1 && shell_grid_cells(bvh, diagonal, so) > kMaxShellCells) {
    so.cell = std::min(1.0, *so.cell * 1.25);
  }
  Mesh shell = offset_shell(bvh, diagonal, so, stats, cells);
  const size_t wanted = static_cast<size_t>(kShellFacesPerFace) * std::max(0, options.faces);
  while (shell.F.size() < wanted && *so.cell > kFinestShellCell) {
    ShellOptions finer = so;
    finer.cell = std::max(kFinestShellCell, 0.5 * *so.cell);
    if (shell_grid_cells(bvh, diagonal, finer) > kMaxShellCells) break;
    so = finer;
    if (cells) *cells = ShellCells{};
    shell = offset_shell(bvh, diagonal, so, stats, cells);
  }
  return shell;
}

}  // namespace

void Pipeline::make_shell(PipelineState& s, StepReport& report) const {
  auto cells = std::make_shared<ShellCells>();
  s.shell = std::make_shared<const Mesh>(
      budget_shell(*bvh_, diagonal_, options_, &s.shell_stats, cells.get()));
  s.shell_cells = std::move(cells);
  s.stage = Stage::Shell;
  const ShellStats& st = s.shell_stats;
  std::string pieces;
  if (st.components > 1 || st.genus > 0 || st.closing > 0) {
    pieces = format(", %d %s, %d %s", st.components, st.components == 1 ? "piece" : "pieces",
                    st.genus, st.genus == 1 ? "handle" : "handles");
    if (st.closing > 0) pieces += format(", gaps up to %d cells closed", 2 * st.closing);
  }
  report.summary = format("shell: %zu vertices, %zu faces, %dx%dx%d cells of %.3g (%d solid)%s",
                          s.shell->V.size(), s.shell->F.size(), st.nx, st.ny, st.nz, st.cell,
                          st.solid_cells, pieces.c_str());
}

Mesh Pipeline::hull_net(PipelineState& s, std::string& summary) const {
  // The contraction keeps a valid net valid, so the net must start clear of the model.
  bool remeshed = false;
  Mesh net = build_clear_net(*s.hull, options_.net, diagonal_, *bvh_,
                             clearance_of(options_) * diagonal_, &s.net_stats, &remeshed);
  const bool fell_back = options_.net.remesh && !remeshed;
  summary = format("net: %zu vertices, %zu faces, %d subdivision levels, min angle %.1f deg%s",
                   net.V.size(), net.F.size(), s.net_stats.levels, s.net_stats.min_angle_deg,
                   fell_back ? " (not remeshed: the remeshed net came too near the model)" : "");
  return net;
}

Mesh Pipeline::shell_net(PipelineState& s, std::string& summary) const {
  Mesh net = decimate_cage(*s.shell, decimate_options(options_, shell_net_faces(options_)));
  s.net_stats = NetStats{};
  s.net_stats.min_angle_deg = mesh_min_angle(net) * 180 / M_PI;
  summary = format("net: %zu vertices, %zu faces from the %zu-face shell, min angle %.1f deg",
                   net.V.size(), net.F.size(), s.shell->F.size(), s.net_stats.min_angle_deg);
  return net;
}

void Pipeline::make_net(PipelineState& s, StepReport& report) {
  Mesh net = net_source(options_) == NetSource::Shell ? shell_net(s, report.summary)
                                                      : hull_net(s, report.summary);
  s.net = std::make_shared<const Mesh>(std::move(net));
  s.cage = s.net;
  s.contract = contract_begin(*s.net, *bvh_, contraction_options(options_), diagonal_,
                              clearance_of(options_));
  s.contract.net = Mesh{};  // positions live in s.cage
  s.cage_distances = known_distances(s.contract.cache, *s.cage);
  work_.contract = std::move(s.contract.cache);
  s.contract.cache = ContractCache{};
  s.stage = Stage::Net;
  report.energy = s.contract.energy;
  report.step = s.contract.step;
}

void Pipeline::contract_once(PipelineState& s, StepReport& report) {
  assert(s.cage && s.contract.topology);
  ContractState& c = s.contract;
  c.cache = std::move(work_.contract);
  c.net = *s.cage;
  report.step = c.step;
  const ContractStepResult r =
      contract_step(c, *bvh_, contraction_options(options_), diagonal_, clearance_of(options_));
  s.cage = std::make_shared<const Mesh>(std::move(c.net));
  c.net = Mesh{};
  s.cage_distances = known_distances(c.cache, *s.cage);
  work_.contract = std::move(c.cache);
  c.cache = ContractCache{};
  s.stage = Stage::Contract;
  report.iteration = c.iteration;
  report.energy = r.energy;
  report.moved = r.moved;
  report.rejected = r.rejected;
  report.max_move = r.max_move;
  report.summary = iteration_summary("contract", c.iteration, r, report.step);
}

void Pipeline::decimate_once(PipelineState& s, StepReport& report) {
  if (s.stage != Stage::Decimate) {
    const Mesh from = split_to_budget(s.stage == Stage::Shell ? *s.shell : *s.cage, s);
    s.model_decimated = false;
    s.box_cage = false;
    work_.decimation.reset();
    work_.model_decimation.reset();
    work_.hull_decimate_stats = DecimateStats{};
    if (decimation_of(options_) == Decimation::Model) {
      start_model_decimation(s, from, s.stage == Stage::Shell ? DecimationPhase::ModelFromShell
                                                             : DecimationPhase::ModelFromCage);
    } else {
      work_.phase = DecimationPhase::Hull;
      work_.decimation = std::make_unique<CageDecimation>(
          from, budget_decimate_options(options_, s.hull.get(), from, diagonal_));
    }
    if (!s.cage) s.cage = s.stage == Stage::Shell ? s.shell : s.cage;
  }
  // A state in the middle of a decimation is only ever the newest, whose decimation is kept.
  assert(work_.decimation || work_.model_decimation);
  s.stage = Stage::Decimate;
  s.cage_distances = nullptr;
  s.next_collapses = nullptr;
  if (!work_.decimating()) {
    report.summary = format("decimate: %zu faces, within the budget of %d: no collapse needed",
                            s.cage->F.size(), options_.faces);
    return;
  }
  const int batch = decimate_batch(options_, (s.decimate_from - options_.faces) / 2);
  if (work_.decimation) {
    CageDecimation& d = *work_.decimation;
    report.collapses = d.step(batch);
    s.cage = std::make_shared<const Mesh>(d.mesh());
    s.decimate_stats = d.stats();
  } else {
    ModelDecimation& d = *work_.model_decimation;
    report.collapses = d.step(batch);
    s.cage = std::make_shared<const Mesh>(d.mesh());
    s.model_decimate_stats = d.stats();
    const ModelDecimateStats& m = d.stats();
    s.decimate_stats = work_.hull_decimate_stats;
    s.decimate_stats.collapses += m.collapses;
    s.decimate_stats.refused_shape += m.refused_shape;
    s.decimate_stats.refused_crossing += m.refused_crossing;
    s.decimate_stats.refused += m.refused_link + m.refused_shape + m.refused_crossing +
                                m.refused_clearance + m.refused_swept;
  }
  const char* why_box = "no collapse left above the budget";
  if (!work_.decimating()) {
    if (static_cast<int>(s.cage->F.size()) > options_.faces) {
      hand_over(s);
    } else if (box_is_tighter(s)) {
      why_box = "tighter than the decimated cage";
      take_box(s);
    }
  }
  if (s.box_cage) {
    report.summary = format("decimate: %s, %zu faces (%s)",
                            box_faces() > 0 ? "the bounding box" : "a polyhedron around the box",
                            s.cage->F.size(), why_box);
    return;
  }
  s.next_collapses = std::make_shared<const std::vector<QueuedCollapse>>(
      work_.decimation ? work_.decimation->next_collapses(kShownCollapses)
                       : work_.model_decimation->next_collapses(kShownCollapses));
  report.summary = format("decimate: %zu faces (%d collapses in this step, %d in all)",
                          s.cage->F.size(), report.collapses, s.decimate_stats.collapses);
}

Mesh Pipeline::split_to_budget(const Mesh& cage, PipelineState& s) const {
  Mesh from = cage;
  s.decimate_splits = 0;
  while (!from.F.empty() && static_cast<int>(from.F.size()) < options_.faces) {
    from = subdivide_midpoint(from);
    ++s.decimate_splits;
  }
  s.decimate_from = static_cast<int>(from.F.size());
  return from;
}

double Pipeline::hull_growth() const { return 2 * clearance_of(options_) * diagonal_; }

void Pipeline::hand_over(PipelineState& s) {
  switch (work_.phase) {
    case DecimationPhase::Hull:
      // The progressive hull can stop above the budget: where two faces of every star face apart
      // (a coarse cage over thin parts) no point lies outside all their planes. The model-aware
      // decimation, whose collapses may move inward, goes on from that cage.
      work_.hull_decimate_stats = s.decimate_stats;
      work_.decimation.reset();
      start_model_decimation(s, *s.cage, DecimationPhase::ModelFromCage);
      break;
    case DecimationPhase::ModelFromCage:
      // From a coarse cage it too can stop above the budget (every star too small to lose an
      // edge); the shell, finer, still has room to collapse: the decimation starts again from it.
      if (s.shell) {
        work_.hull_decimate_stats = DecimateStats{};
        start_model_decimation(s, split_to_budget(*s.shell, s), DecimationPhase::ModelFromShell);
        break;
      }
      [[fallthrough]];
    case DecimationPhase::ModelFromShell: {
      // A budget of a few dozen faces around parts that overlap or interlock can leave no
      // collapse at all: the model's box, as the hull grows it, has the faces asked for and
      // keeps the model inside, the clearance away. Below kBoxFaces a tetrahedron or a bipyramid
      // around that box does.
      if (box_faces() > 0 || enclosing_faces() > 0) take_box(s);
      break;
    }
    case DecimationPhase::Box:
      break;
  }
}

int Pipeline::box_faces() const {
  const int faces = options_.faces - options_.faces % 2;
  return faces >= kBoxFaces ? faces : 0;
}

int Pipeline::enclosing_faces() const {
  const int faces = options_.faces - options_.faces % 2;
  return faces >= kFewestCageFaces && faces < kBoxFaces ? faces : 0;
}

Box Pipeline::grown_box(const PipelineState& s) const { return s.bv.inflated(hull_growth()); }

void Pipeline::take_box(PipelineState& s) {
  work_.decimation.reset();
  work_.model_decimation.reset();
  work_.phase = DecimationPhase::Box;
  s.cage = std::make_shared<const Mesh>(
      box_faces() > 0 ? box_mesh(grown_box(s), box_faces())
                      : enclosing_polyhedron(grown_box(s), enclosing_faces()));
  s.box_cage = true;
}

bool Pipeline::box_is_tighter(const PipelineState& s) const {
  if (box_faces() == 0) return false;
  const Box box = grown_box(s);
  if (!(box.volume() < signed_volume(*s.cage))) return false;
  auto farthest = [&](const auto& points) {
    double most = 0;
    for (const Vec3& p : points) most = std::max(most, bvh_->closest_point(p).distance_sq);
    return most;
  };
  return farthest(box.corners()) <= farthest(s.cage->V);
}

void Pipeline::start_model_decimation(PipelineState& s, const Mesh& from, DecimationPhase phase) {
  work_.model_decimation =
      std::make_unique<ModelDecimation>(from, *bvh_, model_decimate_options(options_), diagonal_);
  work_.phase = phase;
  s.model_decimated = true;
}

void Pipeline::flip(PipelineState& s, StepReport& report) const {
  Mesh coarse = *s.cage;
  FlipOptions fo;
  fo.min_angle_deg = options_.min_angle_deg;
  tighten_by_flips(coarse, *bvh_, clearance_of(options_) * diagonal_, fo, &s.flip_stats);
  s.cage = std::make_shared<const Mesh>(std::move(coarse));
  s.cage_distances = nullptr;
  s.stage = Stage::Flip;
  report.summary = format("flip: %d edges flipped, volume %.4g less", s.flip_stats.flips,
                          preparation_.frame.volume_to_model(s.flip_stats.removed_volume));
}

void Pipeline::lower(PipelineState& s, StepReport& report) const {
  LowerOptions lo;
  lo.rounds = options_.lower_rounds;
  LowerStats& st = s.lower_stats;
  s.cage = std::make_shared<const Mesh>(
      lower_farthest(*s.cage, *bvh_, lo, model_decimate_options(options_), diagonal_, &st));
  s.cage_distances = nullptr;
  s.stage = Stage::Lower;
  report.summary = format("lower: %d of %d rounds kept, %d faces split, farthest %.4g -> %.4g",
                          st.rounds, lo.rounds, st.splits, st.before, st.after);
}

void Pipeline::settle_once(PipelineState& s, StepReport& report) {
  const ContractOptions so = settle_options(options_);
  ContractState& c = s.settle;
  if (s.stage != Stage::Settle) {
    // Only a cage that the decimation or the flips changed settles again.
    s.stage = Stage::Settle;
    const bool decimated = s.decimate_from > options_.faces;
    if (options_.settle_iterations <= 0 || (!decimated && s.flip_stats.flips == 0)) {
      c = ContractState{};
      c.converged = true;
      report.summary = "settle: nothing to settle";
      return;
    }
    c = contract_begin(*s.cage, *bvh_, so, diagonal_, clearance_of(options_));
    if (c.converged) {
      c.net = Mesh{};
      c.cache = ContractCache{};
      report.summary = "settle: settled already";
      return;
    }
  } else {
    c.cache = std::move(work_.settle);
    c.net = *s.cage;
  }
  report.step = c.step;
  const ContractStepResult r = contract_step(c, *bvh_, so, diagonal_, clearance_of(options_));
  s.cage = std::make_shared<const Mesh>(std::move(c.net));
  c.net = Mesh{};
  s.cage_distances = known_distances(c.cache, *s.cage);
  work_.settle = std::move(c.cache);
  c.cache = ContractCache{};
  report.iteration = c.iteration;
  report.energy = r.energy;
  report.moved = r.moved;
  report.rejected = r.rejected;
  report.max_move = r.max_move;
  report.summary = iteration_summary("settle", c.iteration, r, report.step);
}

void Pipeline::make_cage(PipelineState& s, StepReport& report) {
  assert(s.cage);
  s.stage = Stage::Cage;
  work_ = Work{};
  // The cage as the model's units hold it, which is what is written and so what is checked.
  const ModelFrame& frame = preparation_.frame;
  if (!frame.identity()) {
    s.cage = std::make_shared<const Mesh>(frame.to_frame(frame.to_model(*s.cage)));
  }
  const Mesh& cage = *s.cage;
  std::string validity = "not validated";
  if (options_.validate) {
    CheckOptions co;
    co.distances = options_.measure;
    co.model_volumes = model_volumes_;
    co.frame = frame;
    s.check = std::make_shared<const CageCheck>(check_cage(*model_, *bvh_, cage, co));
    validity = s.check->valid() ? "valid" : "NOT valid: " + s.check->reason;
  }
  report.summary = format("cage: %zu vertices, %zu faces, volume %.4g, %s", cage.V.size(),
                          cage.F.size(), frame.volume_to_model(signed_volume(cage)),
                          validity.c_str());
}

}  // namespace autocage
