// Everything here is a call into the core on the pipeline's public API: explain_vertex on the
// contraction that goes on from the state (Pipeline::contraction_at), iteration_refusals on the one
// that made it, vertex_energies, Pipeline::cage_distances, and price_collapse for the picked
// vertex's edges while the decimation runs.
#include "app/teach.h"

#include <algorithm>
#include <cstdio>

#include "core/errors.h"

namespace autocage::app {

namespace {

constexpr const char* kOverlayNames[kOverlayCount] = {"distance",   "energy", "refused",
                                                      "tree-depth", "voxels", "collapse"};

// The contraction that made history(i) (nullopt: no iteration did).
std::optional<ContractionAt> contraction_before(const Pipeline& p, size_t i) {
  if (i == 0 || p.report(i).iteration == 0) return std::nullopt;
  return p.contraction_at(i - 1);
}

VertexExplanation explain(const Pipeline& p, const ContractionAt& c, int vertex) {
  return explain_vertex(c.state, p.model_bvh(), c.options, p.diagonal(), clearance_of(p.options()),
                        vertex);
}

// The collapses of the edges at vertex v of state s's cage, cheapest first.
std::vector<QueuedCollapse> vertex_collapses(const Pipeline& p, const PipelineState& s, int v) {
  const Mesh& cage = *s.cage;
  std::vector<int> ring;
  for (const Tri& t : cage.F) {
    if (t[0] != v && t[1] != v && t[2] != v) continue;
    for (int x : t) {
      if (x != v && std::find(ring.begin(), ring.end(), x) == ring.end()) ring.push_back(x);
    }
  }
  // Priced as the decimation prices them while it keeps to its bound (it drops it only if every
  // edge waits above the budget).
  const DecimateOptions options =
      budget_decimate_options(p.options(), s.hull.get(), cage, p.diagonal());
  std::vector<QueuedCollapse> out;
  for (int u : ring) {
    if (auto c = price_collapse(cage, options, v, u)) out.push_back(*c);
  }
  std::sort(out.begin(), out.end(),
            [](const QueuedCollapse& a, const QueuedCollapse& b) { return a.cost < b.cost; });
  return out;
}

std::shared_ptr<const std::vector<double>> energies_of(const Pipeline& p, const PipelineState& s,
                                                       const std::optional<ContractionAt>& c) {
  const Mesh& cage = *s.cage;
  NetTopology topology;
  const NetTopology* topo = nullptr;
  if (c) {
    topo = c->state.topology.get();
  } else {
    topology.neighbours = vertex_neighbours(cage);
    topo = &topology;
  }
  const ContractOptions options = c ? c->options : contraction_options(p.options());
  return std::make_shared<const std::vector<double>>(
      vertex_energies(cage, *topo, p.model_bvh(), options));
}

}  // namespace

const char* overlay_name(Overlay overlay) { return kOverlayNames[static_cast<int>(overlay)]; }

Overlay parse_overlay(const std::string& name) {
  for (int i = 0; i < kOverlayCount; ++i) {
    if (name == kOverlayNames[i]) return static_cast<Overlay>(i);
  }
  throw OptionError("unknown overlay '" + name +
                    "' (overlays: distance, energy, refused, tree-depth, voxels, collapse)");
}

std::string direction_label(const Candidate& c) {
  if (c.direction < 0) return "stay";
  const int k = c.direction < 13 ? c.direction : c.direction + 1;  // the grid skips (0, 0, 0)
  const int d[3] = {k / 9 - 1, (k / 3) % 3 - 1, k % 3 - 1};
  auto one = [](int x) { return x > 0 ? std::string("+1") : x < 0 ? "-1" : "0"; };
  return "(" + one(d[0]) + ", " + one(d[1]) + ", " + one(d[2]) + ")";
}

std::string describe_outcome(const VertexExplanation& last, const Vec3& now) {
  char text[256];
  const Candidate& chosen = last.candidates[last.chosen];
  // The candidates that lower the energy, best first, and how many of them were refused.
  std::vector<const Candidate*> better;
  for (const Candidate& c : last.candidates) {
    if (c.improves) better.push_back(&c);
  }
  std::sort(better.begin(), better.end(),
            [](const Candidate* a, const Candidate* b) { return a->total < b->total; });
  int refused = 0;
  const Candidate* first_refused = nullptr;
  for (const Candidate* c : better) {
    if (c == &chosen) break;
    ++refused;
    if (!first_refused) first_refused = c;
  }
  const std::string why =
      first_refused ? std::string(" (the best one ") + verdict_name(first_refused->verdict) + ")"
                    : std::string();
  if (last.waiting) {
    return "it waited: the joint check had undone this move in this neighbourhood before";
  }
  if (last.chosen == 26) {
    if (better.empty()) return "it stayed: no candidate lowers its energy";
    std::snprintf(text, sizeof text,
                  "it stayed: all %d candidates that lower its energy were refused%s", refused,
                  why.c_str());
    return text;
  }
  if (now != chosen.position) {
    std::snprintf(text, sizeof text,
                  "its move %s was undone by the joint check: together with its neighbours' "
                  "moves a face met the net or came within the clearance",
                  direction_label(chosen).c_str());
    return text;
  }
  if (refused == 0) {
    std::snprintf(text, sizeof text, "it moved %s, its best candidate: E %.4g -> %.4g",
                  direction_label(chosen).c_str(), last.candidates[26].total, chosen.total);
  } else {
    std::snprintf(text, sizeof text,
                  "it moved %s, its candidate no. %d: E %.4g -> %.4g; %d better refused%s",
                  direction_label(chosen).c_str(), refused + 1, last.candidates[26].total,
                  chosen.total, refused, why.c_str());
  }
  return text;
}

Teach teach_state(const Pipeline& p, const TeachRequest& request) {
  Teach t;
  t.request = request;
  const size_t i = p.cursor();
  const PipelineState& s = p.state();
  if (!s.cage) return t;
  const Mesh& cage = *s.cage;
  const int n = static_cast<int>(cage.V.size());
  const bool picked = request.pick >= 0 && request.pick < n;
  if (!picked && !request.on(Overlay::Distance) && !request.on(Overlay::Energy) &&
      !request.on(Overlay::Refused)) {
    return t;  // nothing asked of the core
  }
  const std::optional<ContractionAt> next = p.contraction_at(i);
  const std::optional<ContractionAt> last = contraction_before(p, i);
  if (picked) {
    PickedVertex v;
    v.vertex = request.pick;
    v.position = cage.V[request.pick];
    if (next) v.next = explain(p, *next, v.vertex);
    if (last) {
      v.last = explain(p, *last, v.vertex);
      v.last_outcome = describe_outcome(*v.last, v.position);
    }
    if (s.stage == Stage::Decimate && !s.model_decimated) {
      v.collapses = vertex_collapses(p, s, v.vertex);
    } else if (s.stage == Stage::Decimate && s.next_collapses) {
      // The model-aware decimation prices a collapse against the model: of its queue, the
      // collapses shown that are of the picked vertex's edges.
      for (const QueuedCollapse& c : *s.next_collapses) {
        if (c.a == v.position || c.b == v.position) v.collapses.push_back(c);
      }
    }
    t.picked = std::move(v);
  }
  if (request.on(Overlay::Distance)) {
    t.distances = p.cage_distances(i);
  }
  if (request.on(Overlay::Energy)) t.energies = energies_of(p, s, next);
  if (request.on(Overlay::Refused) && last) {
    t.refusals = std::make_shared<const std::vector<MoveRefusal>>(iteration_refusals(
        last->state, cage, p.model_bvh(), last->options, p.diagonal(), clearance_of(p.options())));
  }
  return t;
}

}  // namespace autocage::app
