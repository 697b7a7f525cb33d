// What the viewer shows to teach the method, computed by the core for the state on screen: a
// picked vertex's candidates and what the last iteration did to it, and the per-vertex figures
// and per-state data of the overlays. No window: the worker makes it beside each snapshot, and
// the tests call it directly.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/contract.h"
#include "core/decimate.h"
#include "core/pipeline.h"

namespace autocage::app {

/// The overlays of the Display panel and of the script's `overlay NAME on|off`.
enum class Overlay { Distance, Energy, Refused, TreeDepth, Voxels, Collapse };
constexpr int kOverlayCount = 6;
/// "distance", "energy", "refused", "tree-depth", "voxels", "collapse".
const char* overlay_name(Overlay overlay);
/// The inverse of overlay_name; raises OptionError listing the overlays otherwise.
Overlay parse_overlay(const std::string& name);

/// What the view asks of the worker: the vertex picked on the net or cage, the overlays on.
struct TeachRequest {
  int pick = -1;  // a vertex of the state's cage (or net); -1: none
  std::array<bool, kOverlayCount> overlays{};

  bool on(Overlay o) const { return overlays[static_cast<int>(o)]; }
  bool operator==(const TeachRequest& o) const { return pick == o.pick && overlays == o.overlays; }
  bool operator!=(const TeachRequest& o) const { return !(*this == o); }
};

/// The picked vertex in a state.
struct PickedVertex {
  int vertex = -1;
  Vec3 position = Vec3::Zero();
  // Its candidates in the next iteration (a contraction or settle state, or the net and flip
  // states they start from), and in the iteration that made this state.
  std::optional<VertexExplanation> next, last;
  std::string last_outcome;  // what that iteration did to it, in a sentence
  // During the decimation: the collapses of its edges, cheapest first (price_collapse; the
  // model-aware decimation: those of its queue shown, PipelineState::next_collapses).
  std::vector<QueuedCollapse> collapses;
};

/// Everything the view shows beyond the state itself, for one state.
struct Teach {
  TeachRequest request;                // what it was made for
  std::optional<PickedVertex> picked;  // request.pick, if the state's cage has it
  // Per vertex of the state's cage, when their overlay is on and the state has them: the
  // distance to the model (absolute), the energy (equation 1 plus the attraction), and why the
  // iteration that made the state refused a vertex its best move.
  std::shared_ptr<const std::vector<double>> distances, energies;
  std::shared_ptr<const std::vector<MoveRefusal>> refusals;
};

/// The teaching data of the pipeline's current state (history(cursor)).
Teach teach_state(const Pipeline& pipeline, const TeachRequest& request);

/// What an iteration did to a vertex, in a sentence: `last` explains its candidates in that
/// iteration, `now` is where it is after it.
std::string describe_outcome(const VertexExplanation& last, const Vec3& now);

/// "(+1, 0, -1)": a candidate's grid direction; "stay" for staying.
std::string direction_label(const Candidate& candidate);

}  // namespace autocage::app
