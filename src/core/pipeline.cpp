// The pipeline: the stages of Kanaya et al. as a history of immutable states. step() computes the
// next state from the current one; the history lets a viewer go back and scrub, and stepping
// forward again replays it instead of recomputing (every stage is deterministic).
#include "core/pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "core/convex_hull.h"
#include "core/errors.h"
#include "core/flip.h"
#include "core/geometry.h"

namespace autocage {

namespace {

constexpr const char* kStageNames[kStageCount] = {"model", "bv",       "tree", "hull",
                                                  "net",   "contract", "cage"};

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

void validate_model(const Mesh& model) {
  if (model.V.empty() || model.F.empty()) throw InputError("", "the model has no triangles");
  for (const Vec3& v : model.V) {
    if (!v.allFinite()) throw InputError("", "the model has a non-finite coordinate");
  }
  const int n = static_cast<int>(model.V.size());
  for (const Tri& t : model.F) {
    for (int i : t) {
      if (i < 0 || i >= n) throw InputError("", "the model has a face index out of range");
    }
  }
  if (!(bounding_box(model.V).diagonal() > 0)) {
    throw InputError("", "the model has no extent (all vertices coincide)");
  }
}

}  // namespace

const char* stage_name(Stage stage) { return kStageNames[static_cast<int>(stage)]; }

Stage parse_stage(const std::string& name) {
  for (int i = 0; i < kStageCount; ++i) {
    if (name == kStageNames[i]) return static_cast<Stage>(i);
  }
  throw OptionError("unknown stage '" + name +
                    "' (stages: model, bv, tree, hull, net, contract, cage)");
}

NetSource net_source(const PipelineOptions& options) {
  if (options.source != NetSource::Auto) return options.source;
  return options.decimate.faces > 0 ? NetSource::Shell : NetSource::Hull;
}

ContractOptions contraction_options(const PipelineOptions& options) {
  ContractOptions c = options.contract;
  const bool shell = net_source(options) == NetSource::Shell;
  if (options.auto_attraction) c.attraction = shell ? kShellAttraction : kHullAttraction;
  if (options.auto_max_iter) {
    c.max_iter =
        shell && options.decimate.faces > 0 ? kSettleIterations : ContractOptions{}.max_iter;
  }
  return c;
}

int shell_net_faces(const PipelineOptions& options) {
  if (options.shell_faces > 0) return options.shell_faces;
  return std::max(1200, 4 * options.decimate.faces);
}

ShellOptions shell_options(const PipelineOptions& options) {
  ShellOptions so = options.shell;
  // The shell keeps more than the clearance from the model, so the net starts valid.
  so.offset = std::max(so.offset, 1.5 * options.contract.clearance);
  // About two dozen faces per piece at least: pieces beyond that are joined.
  if (options.decimate.faces > 0) so.max_components = std::max(1, options.decimate.faces / 24);
  return so;
}

Stage first_stage_changed(const PipelineOptions& a, const PipelineOptions& b) {
  if (a.bv.type != b.bv.type) return Stage::Bv;
  if (a.tree.split.str() != b.tree.split.str()) return Stage::Tree;
  // The hull is inflated by the clearance.
  if (a.contract.clearance != b.contract.clearance) return Stage::Hull;
  const NetOptions &na = a.net, &nb = b.net;
  const NetSource sa = net_source(a), sb = net_source(b);
  if (sa != sb) return Stage::Net;
  const ShellOptions ha = shell_options(a), hb = shell_options(b);
  if (sa == NetSource::Shell &&
      (ha.cell != hb.cell || ha.offset != hb.offset || ha.max_components != hb.max_components ||
       shell_net_faces(a) != shell_net_faces(b))) {
    return Stage::Net;
  }
  if (sa == NetSource::Hull &&
      (na.subdiv_levels != nb.subdiv_levels || na.target_edge != nb.target_edge ||
       na.remesh != nb.remesh || na.remesh_iterations != nb.remesh_iterations)) {
    return Stage::Net;
  }
  const ContractOptions ca = contraction_options(a), cb = contraction_options(b);
  if (ca.alpha != cb.alpha || ca.attraction != cb.attraction || ca.step != cb.step ||
      ca.min_step != cb.min_step || ca.threshold != cb.threshold || ca.patience != cb.patience ||
      ca.max_iter != cb.max_iter || ca.collision != cb.collision) {
    return Stage::Contract;
  }
  const DecimateOptions &da = a.decimate, &db = b.decimate;
  if (da.faces != db.faces || da.min_angle_deg != db.min_angle_deg ||
      da.refine_iterations != db.refine_iterations) {
    return Stage::Cage;
  }
  return static_cast<Stage>(kStageCount);
}

Pipeline::Pipeline(Mesh model, PipelineOptions options) : options_(std::move(options)) {
  validate_model(model);
  model_ = std::make_shared<const Mesh>(std::move(model));
  bvh_ = std::make_unique<TriangleBvh>(*model_);
  diagonal_ = bounding_box(model_->V).diagonal();
  reset();
}

void Pipeline::reset() {
  history_.assign(1, PipelineState{});
  StepReport start;
  start.summary = format("model: %zu vertices, %zu faces", model_->V.size(), model_->F.size());
  reports_.assign(1, start);
  cursor_ = 0;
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
    if (cursor_ >= keep) {
      cursor_ = keep - 1;
    }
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
  // Only the newest state's contraction cache is read again (an empty one is always correct):
  // it moves on to the next state instead of being copied, and the history keeps none.
  ContractCache cache = std::move(history_[cursor_].contract.cache);
  history_[cursor_].contract.cache = ContractCache{};
  PipelineState next = advance(history_[cursor_], std::move(cache), report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

Mesh Pipeline::hull_net(PipelineState& s, StepReport& report) const {
  const double clearance = options_.contract.clearance * diagonal_;
  Mesh net = build_net(*s.hull, options_.net, diagonal_, &s.net_stats);
  // The contraction keeps a valid net valid, so the net must start clear of the model. The
  // hull is 2 * clearance away from it; a remeshed net cutting a sharp hull edge could come
  // nearer, and then the plain subdivided hull (on the hull itself) is used instead.
  bool clear = true;
  for (const Tri& t : net.F) {
    if (bvh_->triangle_within(net.V[t[0]], net.V[t[1]], net.V[t[2]], clearance)) {
      clear = false;
      break;
    }
  }
  if (!clear) {
    // Subdivided only, with no more levels than keep it near the size the remesher aims at.
    NetOptions plain = options_.net;
    plain.remesh = false;
    const double target_faces = std::max<double>(net.F.size(), 2.0 * s.hull->F.size());
    int levels = 0;
    while (levels < 6 && s.hull->F.size() * std::pow(4.0, levels + 1) <= target_faces) ++levels;
    if (plain.subdiv_levels < 0 || plain.subdiv_levels > levels) plain.subdiv_levels = levels;
    net = build_net(*s.hull, plain, diagonal_, &s.net_stats);
  }
  report.summary =
      format("net: %zu vertices, %zu faces, %d subdivision levels, min angle %.1f deg%s",
             net.V.size(), net.F.size(), s.net_stats.levels, s.net_stats.min_angle_deg,
             clear ? "" : " (not remeshed: the remeshed net came too near the model)");
  return net;
}

Mesh Pipeline::shell_net(PipelineState& s, StepReport& report) const {
  s.shell = std::make_shared<const Mesh>(
      offset_shell(*bvh_, diagonal_, shell_options(options_), &s.shell_stats));
  DecimateOptions d = options_.decimate;
  d.faces = shell_net_faces(options_);
  d.refine_iterations = 0;
  DecimateStats stats;
  Mesh net = decimate_cage(*s.shell, d, &stats);
  s.net_stats = NetStats{};
  s.net_stats.min_angle_deg = mesh_min_angle(net) * 180 / M_PI;
  std::string pieces;
  const ShellStats& st = s.shell_stats;
  if (st.components > 1 || st.genus > 0 || st.closing > 0) {
    pieces = format(", %d %s, %d %s", st.components, st.components == 1 ? "piece" : "pieces",
                    st.genus, st.genus == 1 ? "handle" : "handles");
    if (st.closing > 0) pieces += format(", gaps up to %d cells closed", 2 * st.closing);
  }
  report.summary = format(
      "net: %zu vertices, %zu faces from a %zu-face shell (%dx%dx%d cells%s), min angle %.1f deg",
      net.V.size(), net.F.size(), s.shell->F.size(), s.shell_stats.nx, s.shell_stats.ny,
      s.shell_stats.nz, pieces.c_str(), s.net_stats.min_angle_deg);
  return net;
}

PipelineState Pipeline::advance(const PipelineState& from, ContractCache cache,
                                StepReport& report) const {
  PipelineState s = from;
  const Mesh& model = *model_;
  const double clearance = options_.contract.clearance * diagonal_;
  switch (from.stage) {
    case Stage::Model: {
      s.bv = fit_box(model.V, {}, options_.bv.type);
      s.stage = Stage::Bv;
      report.summary = format("bv: %s, extents %.4g x %.4g x %.4g",
                              options_.bv.type == BvType::Aabb ? "AABB" : "OBB", 2 * s.bv.half.x(),
                              2 * s.bv.half.y(), 2 * s.bv.half.z());
      break;
    }
    case Stage::Bv: {
      s.tree = std::make_shared<const BvTree>(build_bv_tree(model.V, options_.bv, options_.tree));
      s.stage = Stage::Tree;
      report.summary =
          format("tree: split %s, %zu nodes, %zu leaves", options_.tree.split.str().c_str(),
                 s.tree->nodes.size(), s.tree->leaves.size());
      break;
    }
    case Stage::Tree: {
      // The leaves' boxes touch the model; grown by twice the clearance, the hull (and the net on
      // it) starts at a safe distance, and a flat model still gets a solid hull.
      std::vector<Vec3> corners;
      corners.reserve(8 * s.tree->leaves.size());
      for (int leaf : s.tree->leaves) {
        for (const Vec3& c : s.tree->nodes[leaf].box.inflated(2 * clearance).corners()) {
          corners.push_back(c);
        }
      }
      s.hull = std::make_shared<const Mesh>(convex_hull(corners));
      s.stage = Stage::Hull;
      report.summary = format("hull: %zu vertices, %zu faces, volume %.4g", s.hull->V.size(),
                              s.hull->F.size(), signed_volume(*s.hull));
      break;
    }
    case Stage::Hull: {
      Mesh net;
      if (net_source(options_) == NetSource::Shell) {
        net = shell_net(s, report);
      } else {
        net = hull_net(s, report);
      }
      s.net = std::make_shared<const Mesh>(std::move(net));
      s.cage = s.net;
      s.contract = contract_begin(*s.net, *bvh_, contraction_options(options_), diagonal_);
      s.contract.net = Mesh{};  // positions live in s.cage
      s.stage = Stage::Net;
      report.energy = s.contract.energy;
      report.step = s.contract.step;
      break;
    }
    case Stage::Net:
    case Stage::Contract: {
      if (from.stage == Stage::Contract && from.contract.converged) {
        s.stage = Stage::Cage;
        report.energy = from.contract.energy;
        report.iteration = from.contract.iteration;
        const DecimateOptions& d = options_.decimate;
        if (d.faces > 0) {
          ContractOptions refine = contraction_options(options_);
          refine.max_iter = d.refine_iterations;
          refine.step = std::max(refine.min_step, 0.5 * refine.step);
          auto settle = [&](Mesh& cage) {
            if (d.refine_iterations <= 0) return;
            ContractState c = contract_begin(cage, *bvh_, refine, diagonal_);
            while (!c.converged) contract_step(c, *bvh_, refine, diagonal_);
            cage = std::move(c.net);
          };
          // Coarsen to the budget; at its final face count the cage can still lose volume by
          // edge flips; then it settles onto the model again. Settling between the two as well
          // cost up to half of this stage again for no better cage: at 300 faces on the seven
          // assets and five damaged bunnies, median volume to hull 0.542 against 0.540 now,
          // median Hausdorff 0.050 both, mean 0.050 against 0.048, worst 0.079 against 0.069.
          Mesh coarse = *s.cage;
          const bool decimated = static_cast<int>(coarse.F.size()) > d.faces;
          if (decimated) coarse = decimate_cage(coarse, d, &s.decimate_stats);
          FlipOptions fo;
          fo.min_angle_deg = d.min_angle_deg;
          tighten_by_flips(coarse, *bvh_, clearance, fo, &s.flip_stats);
          if (decimated || s.flip_stats.flips > 0) settle(coarse);
          s.cage = std::make_shared<const Mesh>(std::move(coarse));
        }
        report.summary = format(
            "cage: %zu vertices, %zu faces, volume %.4g after %d iterations"
            " (%d collapses, %d flips)",
            s.cage->V.size(), s.cage->F.size(), signed_volume(*s.cage), from.contract.iteration,
            s.decimate_stats.collapses, s.flip_stats.flips);
        break;
      }
      ContractState work = from.contract;
      work.cache = std::move(cache);
      work.net = *from.cage;
      report.step = work.step;
      const ContractStepResult r =
          contract_step(work, *bvh_, contraction_options(options_), diagonal_);
      s.cage = std::make_shared<const Mesh>(std::move(work.net));
      work.net = Mesh{};
      s.contract = std::move(work);
      s.stage = Stage::Contract;
      report.iteration = s.contract.iteration;
      report.energy = r.energy;
      report.moved = r.moved;
      report.rejected = r.rejected;
      report.max_move = r.max_move;
      report.summary = format("contract %d: E %.6g, moved %d, blocked %d, undone %d, step %.3g%s",
                              s.contract.iteration, r.energy, r.moved, r.blocked, r.rejected,
                              report.step, r.halved ? " (halved)" : "");
      break;
    }
    case Stage::Cage:
      break;
  }
  return s;
}

}  // namespace autocage
