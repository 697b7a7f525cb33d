// Elastic contraction of the triangular net (Kanaya et al., section 2.4).
//
// Energy (equation 1): E(x) = alpha * sum_{i=0..5} [max_j (p(v_j) - p(x)) . e_i]^2. Along one
// axis the two directions give (M - x)^2 + (x - m)^2 with M, m the largest and smallest neighbour
// coordinate, so E is minimal at the centre of the neighbours' bounding box: on a convex net every
// vertex is pulled inwards and the net shrinks onto the model like an elastic membrane.
//
// One iteration (Jacobi): every vertex, reading its neighbours' current positions, ranks its
// position and the 26 grid neighbours x + delta * d, d in {-1,0,1}^3, by energy, and keeps the
// best one whose incident triangles pass the per-vertex collision test. Then all moves are
// applied together.
//
// Collision modes:
// - Paper: a net edge incident to x at the new position must not cross a model face. Cheap, but a
//   model vertex can still poke through a face, and moves made together are not re-checked.
// - Strict (default): a triangle may not come closer to the model than the clearance c, and no two
//   non-adjacent net triangles may meet. After the Jacobi update every triangle touched by a move
//   is re-checked with all its vertices at their new places, against the model and against the
//   rest of the net; the moves of offending triangles are undone, and the check repeats until the
//   state is consistent (the previous state was valid, so this ends). With delta <= c a point of
//   a moving triangle travels at most delta * sqrt(3), so a model point it swept over would be
//   within delta * sqrt(3) / 2 < c of the start or the end position: no thin feature is jumped.
//
// Stopping rule: at each delta, iterate until nothing moves, or E stops falling by more than
// threshold * E_start for `patience` iterations; then halve delta, down to min_step.
//
// Reuse (the result is bit for bit that of evaluating everything every iteration): a vertex's
// choice reads only its position, its 1-ring, delta and the fixed model, so only vertices next
// to a move choose again; the others keep their choice (ContractState::cache). Near the model
// most vertices are blocked and stay, so late iterations evaluate a few dozen vertices. The cache
// also keeps each vertex's closest model point (for the attraction term and the energy) and, per
// candidate, the face that collided and the faces that passed, valid while those faces do not
// move: a vertex chooses again because a neighbour moved, which changes only the faces they share.
// The joint re-check tests a face against the model only when no single vertex's test already
// covers it, and after its first round only re-checks the faces that moved back.
#include "core/contract.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include "core/geometry.h"

namespace autocage {

namespace {

// Per-axis extremes of a vertex's neighbours: E(x) only needs these.
struct RingBox {
  Vec3 lo, hi;
};

RingBox ring_box(const Mesh& net, const std::vector<int>& ring) {
  RingBox b{Vec3::Constant(std::numeric_limits<double>::infinity()),
            Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (int j : ring) {
    b.lo = b.lo.cwiseMin(net.V[j]);
    b.hi = b.hi.cwiseMax(net.V[j]);
  }
  return b;
}

double vertex_energy(const Vec3& x, const RingBox& b, double alpha) {
  return alpha * ((b.hi - x).squaredNorm() + (x - b.lo).squaredNorm());
}

const std::array<Vec3, 26>& grid_directions() {
  static const std::array<Vec3, 26> dirs = [] {
    std::array<Vec3, 26> d;
    int k = 0;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (x || y || z) d[k++] = Vec3(x, y, z);
    return d;
  }();
  return dirs;
}

// Position of vertex `v` of face t, with v's position replaced by p.
inline const Vec3& corner(const Mesh& net, const Tri& t, int k, int v, const Vec3& p) {
  return t[k] == v ? p : net.V[t[k]];
}

double min_face_area(double diagonal) { return 1e-10 * diagonal * diagonal; }

double tan_min_angle(const ContractOptions& options) {
  return options.min_angle_deg > 0 ? std::tan(std::min(options.min_angle_deg, 89.0) * M_PI / 180)
                                   : 0.0;
}

// Does moving vertex v of `net` to p keep its faces well-formed (not degenerate, not flipped
// by more than ~80 degrees in one move, and with tan_min_angle > 0 no angle below that one's)?
bool faces_stay_sound(const Mesh& net, const std::vector<int>& faces, int v, const Vec3& p,
                      double min_area, double tan_min_angle) {
  for (int f : faces) {
    const Tri& t = net.F[f];
    const Vec3 &a = corner(net, t, 0, v, p), &b = corner(net, t, 1, v, p),
               &c = corner(net, t, 2, v, p);
    const Vec3 n_new = (b - a).cross(c - a);
    const Vec3 n_old = (net.V[t[1]] - net.V[t[0]]).cross(net.V[t[2]] - net.V[t[0]]);
    if (0.5 * n_new.norm() < min_area) return false;
    if (n_new.dot(n_old) < 0.17 * n_new.norm() * n_old.norm()) return false;
    if (tan_min_angle > 0 && has_angle_below(a, b, c, tan_min_angle)) return false;
  }
  return true;
}

// ContractCache::flags.
constexpr unsigned char kValid = 1;    // dir, room and the other flags hold at the cached positions
constexpr unsigned char kBlocked = 2;  // a lower-energy candidate collided
constexpr unsigned char kTested = 4;   // the chosen move passed the model test of all its faces

bool same_point(const Vec3& a, const Vec3& b) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

// Slack between vertex v and the model (see contract_step). closest_sq: v's squared distance to
// the model if known (attraction), else negative.
double vertex_room(const Mesh& net, const NetTopology& topo, const TriangleBvh& model, int v,
                   double delta, double clearance, double closest_sq) {
  double r = 0;
  for (int j : topo.neighbours[v]) r = std::max(r, (net.V[j] - net.V[v]).norm());
  const double needed = r + 2 * delta * std::sqrt(3.0) + clearance;
  if (closest_sq >= 0) return std::isinf(closest_sq) ? 1.0 : std::sqrt(closest_sq) - needed;
  const auto c = model.closest_point(net.V[v], needed * needed);
  return c.face < 0 ? 1.0 : std::sqrt(c.distance_sq) - needed;
}

struct VertexChoice {
  int dir = -1;  // grid direction, -1: stay
  unsigned char flags = kValid;
  CandidateVerdict refused = CandidateVerdict::Passes;  // why the first refused candidate was
};

// What a vertex ranks its candidates by: equation 1 over its ring's box, plus the attraction
// toward `anchor` (the model point nearest the vertex) when there is one.
struct CandidateEnergy {
  RingBox box;
  const Vec3* anchor;
  double alpha, beta;

  double spring(const Vec3& x) const { return vertex_energy(x, box, alpha); }
  double attraction(const Vec3& x) const { return beta * (x - *anchor).squaredNorm(); }
  double operator()(const Vec3& x) const {
    double e = spring(x);
    if (anchor) e += attraction(x);
    return e;
  }
};

// What the per-vertex collision test has learnt about a vertex's candidates: its entries of the
// ContractCache's arrays (empty ones for a test from scratch).
struct CandidateMemory {
  std::array<signed char, 26>& blocker;
  std::array<uint32_t, 26>& clear;
  std::array<ContractCache::Witness, 26>& witness;
};

// The per-vertex collision test of vertex v's candidates.
struct CandidateTest {
  const Mesh& net;
  const NetTopology& topo;
  const TriangleBvh& model;
  int v;
  bool strict;
  bool free;  // v is so far from the model that no candidate needs the model test (contract_step)
  double clearance, min_area;
  double tan_angle;  // tan_min_angle(options): no face angle below it (0: any)

  // Candidate k, v moved to p: Passes, or why not. hot: the face that collided last, tested
  // first (the next candidate, a neighbour, likely hits too); updated.
  CandidateVerdict verdict(int k, const Vec3& p, CandidateMemory& memory, int& hot) const {
    if (!strict) {
      for (int j : topo.neighbours[v]) {
        if (model.segment_hits(p, net.V[j])) return CandidateVerdict::CrossesModel;
      }
      return CandidateVerdict::Passes;
    }
    const auto& faces = topo.faces[v];
    if (memory.blocker[k] >= 0 && !free) return CandidateVerdict::TooNear;  // still too near
    if (!faces_stay_sound(net, faces, v, p, min_area, tan_angle)) return CandidateVerdict::Folds;
    if (free) return CandidateVerdict::Passes;
    const int nf = static_cast<int>(faces.size());
    // The model triangle that blocked this candidate before usually still does: one pair test
    // instead of a search.
    const ContractCache::Witness& w = memory.witness[k];
    uint32_t& passed = memory.clear[k];
    if (w.face >= 0 && w.slot < nf && !(w.slot < 32 && (passed & (uint32_t{1} << w.slot)))) {
      const Tri& t = net.F[faces[w.slot]];
      if (model.face_within(w.face, corner(net, t, 0, v, p), corner(net, t, 1, v, p),
                            corner(net, t, 2, v, p), clearance)) {
        hot = w.slot;
        if (w.slot < 127) memory.blocker[k] = static_cast<signed char>(w.slot);
        return CandidateVerdict::TooNear;
      }
    }
    for (int i = 0; i < nf; ++i) {
      const int slot = (hot + i) % nf;
      const uint32_t bit = slot < 32 ? uint32_t{1} << slot : 0;
      if (passed & bit) continue;  // passed before, and nothing it depends on moved
      const Tri& t = net.F[faces[slot]];
      const int hit = model.triangle_within_face(corner(net, t, 0, v, p), corner(net, t, 1, v, p),
                                                 corner(net, t, 2, v, p), clearance);
      if (hit >= 0) {
        hot = slot;
        memory.witness[k] = {hit, slot};
        if (slot < 127) memory.blocker[k] = static_cast<signed char>(slot);
        return CandidateVerdict::TooNear;
      }
      passed |= bit;
    }
    return CandidateVerdict::Passes;
  }
};

// Only strict improvements: a move must lower E by more than rounding noise.
double min_gain(double e0, double delta) { return 1e-12 * (e0 + delta * delta); }

// Vertex v's move: the lowest-energy candidate that passes the per-vertex collision test. Reads
// only v, its 1-ring, delta and the model, which is what lets contract_step reuse it.
VertexChoice choose_move(const Mesh& net, const NetTopology& topo, const TriangleBvh& model, int v,
                         double delta, double room, const Vec3* anchor,
                         const ContractOptions& options, double clearance, double min_area,
                         CandidateMemory memory) {
  VertexChoice choice;
  const auto& ring = topo.neighbours[v];
  if (ring.empty()) return choice;
  const auto& dirs = grid_directions();
  const CandidateEnergy energy{ring_box(net, ring), anchor, options.alpha,
                               options.attraction_or_default()};
  const Vec3& x = net.V[v];
  const double e0 = energy(x);
  std::array<std::pair<double, int>, 26> ranked;
  for (int k = 0; k < 26; ++k) ranked[k] = {energy(x + delta * dirs[k]), k};
  std::sort(ranked.begin(), ranked.end());
  const double gain = min_gain(e0, delta);
  const bool strict = options.collision == Collision::Strict;
  // Far from the model a candidate needs only the shape test.
  const CandidateTest test{net, topo,      model,    v, strict, room > 0 && strict, clearance,
                           min_area, tan_min_angle(options)};
  int hot = 0;
  for (const auto& [e, k] : ranked) {
    if (e >= e0 - gain) break;
    const CandidateVerdict verdict = test.verdict(k, x + delta * dirs[k], memory, hot);
    if (verdict == CandidateVerdict::Passes) {
      choice.dir = k;
      if (strict && !test.free) choice.flags |= kTested;
      return choice;
    }
    choice.flags |= kBlocked;
    if (choice.refused == CandidateVerdict::Passes) choice.refused = verdict;
  }
  return choice;
}

// Step 2 of strict mode: the moves in `moves` have been applied to `net`; undoes moves until no
// face that moved is degenerate, has an angle below the least (tan_min_angle > 0: two corners
// that each moved alone kept it, together may not), too close to the model or meets another net
// face. Rounds: check, then undo one move per offending face (the highest-numbered moving
// vertex, so the result does not depend on the order of the checks), until a round finds
// nothing. A face is good in a round if it was good in the one before and neither it nor a face
// near it moved back, so after the first round only the faces that moved back are checked,
// against everything near them, and a pair of faces is tested once. A kTested flag says v's
// move passed the model test of all its faces with the others in place, so a face that only v
// moves clears the model. `room`: see contract_step. Returns the number of moves undone.
int undo_conflicting_moves(Mesh& net, const NetTopology& topo, const std::vector<Vec3>& previous,
                           std::vector<char>& moves, const std::vector<unsigned char>& flags,
                           const std::vector<double>& room, const TriangleBvh& model,
                           double clearance, double min_area, double tan_min_angle,
                           TriangleBvh& self) {
  const int n = static_cast<int>(net.V.size());
  const size_t nf = net.F.size();
  // changed: faces with a moving vertex (the ones to keep valid); query: faces to check this
  // round (all changed faces first, then the ones that moved back).
  std::vector<char> changed(nf, 0), query(nf, 0), model_pass(nf, 0), bad(nf, 0);
  std::vector<int> changed_list, query_list, moved_back;
  int undone = 0;
  for (int round = 0;; ++round) {
    // In the order the undo below goes through them (it matters: an undo changes which vertex a
    // later face undoes).
    std::fill(changed.begin(), changed.end(), 0);
    changed_list.clear();
    for (int v = 0; v < n; ++v) {
      if (!moves[v]) continue;
      for (int f : topo.faces[v]) {
        if (!changed[f]) {
          changed[f] = 1;
          changed_list.push_back(f);
        }
      }
    }
    if (changed_list.empty()) break;
    if (round == 0) {
      query_list = changed_list;
      for (int f : query_list) query[f] = 1;
    }
    for (int f : query_list) {
      if (!changed[f] || model_pass[f]) continue;
      int movers = 0, mover = -1;
      for (int v : net.F[f]) {
        if (moves[v]) {
          ++movers;
          mover = v;
        }
      }
      if (movers == 1 && (flags[mover] & kTested)) model_pass[f] = 1;
    }
    if (round > 0) {
      self.refit();
    } else if (self.triangles() != nf) {
      self = TriangleBvh::boxes_only(net);
    } else {
      self.refit(net);
    }
    std::fill(bad.begin(), bad.end(), 0);
#pragma omp parallel for schedule(dynamic, 16)
    for (long i = 0; i < static_cast<long>(query_list.size()); ++i) {
      const int f = query_list[i];
      const Tri& t = net.F[f];
      const Vec3 &a = net.V[t[0]], &b = net.V[t[1]], &c = net.V[t[2]];
      bool f_bad = false;
      if (changed[f]) {
        if (0.5 * (b - a).cross(c - a).norm() < min_area) {
          f_bad = true;
        } else if (tan_min_angle > 0 && has_angle_below(a, b, c, tan_min_angle)) {
          f_bad = true;
        } else if (!model_pass[f]) {
          const bool far = room[t[0]] > 0 && room[t[1]] > 0 && room[t[2]] > 0;
          if (!far && model.triangle_within(a, b, c, clearance)) {
            f_bad = true;
          } else {
            model_pass[f] = 1;
          }
        }
      }
      Aabb box;
      box.extend(a);
      box.extend(b);
      box.extend(c);
      self.for_each_near(box, 0.0, [&](int g) {
        if (g == f || (query[g] && g < f)) return true;  // a pair of queries is the lower one's
        // Two faces where they were are fine (the state before the moves was valid); a face
        // already found bad learns nothing from a pair unless the other face can.
        if (!changed[g] && (!changed[f] || f_bad)) return true;
        if (mesh_faces_conflict(net.V, t, net.F[g])) {
          if (changed[f]) f_bad = true;
          if (changed[g]) {
#pragma omp atomic write
            bad[g] = 1;
          }
        }
        return true;
      });
      if (f_bad) {
#pragma omp atomic write
        bad[f] = 1;
      }
    }
    moved_back.clear();
    for (int f : changed_list) {
      if (!bad[f]) continue;
      int undo = -1;
      for (int v : net.F[f]) {
        if (moves[v]) undo = std::max(undo, v);
      }
      if (undo >= 0 && moves[undo]) {
        moves[undo] = 0;
        net.V[undo] = previous[undo];
        moved_back.push_back(undo);
        ++undone;
      }
    }
    if (moved_back.empty()) break;
    // The next round checks the faces that moved back.
    for (int f : query_list) query[f] = 0;
    query_list.clear();
    for (int v : moved_back) {
      for (int f : topo.faces[v]) {
        if (!query[f]) {
          query[f] = 1;
          query_list.push_back(f);
        }
        model_pass[f] = 0;
      }
    }
  }
  return undone;
}

// The sum of the positions of v and its 1-ring, which identifies the neighbourhood a waiting
// vertex (ContractState::undone_at) was undone in.
Vec3 ring_sum(const std::vector<Vec3>& positions, const NetTopology& topo, int v) {
  Vec3 s = positions[v];
  for (int j : topo.neighbours[v]) s += positions[j];
  return s;
}

// Sum of the squared model distances, in vertex order so that it does not depend on the threads.
double attraction_sum(const std::vector<double>& closest_sq) {
  double d2 = 0;
  for (double d : closest_sq) d2 += d;
  return d2;
}

// Forgets what ContractCache::blocker and ContractCache::clear know about faces that vertex u
// moved.
void forget_blockers(ContractCache& cache, const Mesh& net, const NetTopology& topo, int u) {
  cache.blocker[u].fill(-1);
  cache.clear[u].fill(0);
  for (int v : topo.neighbours[u]) {
    for (signed char& slot : cache.blocker[v]) {
      if (slot < 0) continue;
      const Tri& t = net.F[topo.faces[v][slot]];
      if (t[0] == u || t[1] == u || t[2] == u) slot = -1;
    }
    uint32_t moved = 0;  // v's faces that have u
    const auto& faces = topo.faces[v];
    for (size_t slot = 0; slot < faces.size() && slot < 32; ++slot) {
      const Tri& t = net.F[faces[slot]];
      if (t[0] == u || t[1] == u || t[2] == u) moved |= uint32_t{1} << slot;
    }
    if (moved == 0) continue;
    for (uint32_t& bits : cache.clear[v]) bits &= ~moved;
  }
}

// The nearest model points of `vertices` at their positions in `net` (infinitely far: no model).
// warm: cache.closest holds model points near them (the nearest before a move), and the search
// looks no further than those, which lets it drop most of the model at once. A bound no shorter
// than the distance gives the same point; one that rounding made shorter finds none, and the
// search is made again without it.
void update_closest(ContractCache& cache, const TriangleBvh& model, const Mesh& net,
                    const std::vector<int>& vertices, bool warm) {
#pragma omp parallel for schedule(dynamic, 16)
  for (long i = 0; i < static_cast<long>(vertices.size()); ++i) {
    const int v = vertices[i];
    TriangleBvh::Closest c;
    if (warm && std::isfinite(cache.closest_sq[v])) {
      const double reach = (net.V[v] - cache.closest[v]).norm() * (1 + 1e-9);
      c = model.closest_point(net.V[v], reach * reach);
    }
    if (c.face < 0) c = model.closest_point(net.V[v]);
    cache.closest[v] = c.point;
    cache.closest_sq[v] = c.face < 0 ? std::numeric_limits<double>::infinity() : c.distance_sq;
  }
}

// Points the cache at this run and fills the closest points (attraction) for the net's positions.
void reset_cache(ContractCache& cache, const Mesh& net, const NetTopology& topology,
                 const TriangleBvh& model, const ContractOptions& options, double diagonal,
                 double clearance) {
  const int n = static_cast<int>(net.V.size());
  cache.at = net.V;
  cache.dir.assign(n, -1);
  cache.flags.assign(n, 0);
  cache.room.assign(n, -1.0);
  std::array<signed char, 26> unknown;
  unknown.fill(-1);
  cache.blocker.assign(n, unknown);
  cache.clear.assign(n, std::array<uint32_t, 26>{});
  cache.witness.assign(n, std::array<ContractCache::Witness, 26>{});
  cache.model = &model;
  cache.topology = &topology;
  cache.step = 0;
  cache.alpha = options.alpha;
  cache.attraction = options.attraction_or_default();
  cache.clearance = clearance;
  cache.diagonal = diagonal;
  cache.collision = options.collision;
  cache.min_angle_deg = options.min_angle_deg;
  const bool attract = cache.attraction > 0;
  cache.self = TriangleBvh();
  cache.closest.assign(attract ? n : 0, Vec3::Zero());
  cache.closest_sq.assign(attract ? n : 0, 0.0);
  if (!attract) return;
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  update_closest(cache, model, net, all, false);
}

bool cache_fits(const ContractCache& cache, const Mesh& net, const NetTopology& topology,
                const TriangleBvh& model, const ContractOptions& options, double diagonal,
                double clearance) {
  return cache.model == &model && cache.topology == &topology && cache.at.size() == net.V.size() &&
         cache.alpha == options.alpha && cache.attraction == options.attraction_or_default() &&
         cache.clearance == clearance && cache.diagonal == diagonal &&
         cache.collision == options.collision && cache.min_angle_deg == options.min_angle_deg;
}

// A vertex's move chosen from scratch (an empty cache), as contract_step would choose it: the
// same choose_move, with the closest model point and the room found again. anchor: the closest
// model point (with attraction). memory: where the tests' findings go.
VertexChoice fresh_choice(const ContractState& state, const TriangleBvh& model,
                          const ContractOptions& options, double clearance, double min_area, int v,
                          const Vec3* anchor, double closest_sq, CandidateMemory memory) {
  const double room =
      vertex_room(state.net, *state.topology, model, v, state.step, clearance, closest_sq);
  return choose_move(state.net, *state.topology, model, v, state.step, room, anchor, options,
                     clearance, min_area, memory);
}

// Empty findings of the collision test, for a vertex tested from scratch.
struct FreshMemory {
  std::array<signed char, 26> blocker;
  std::array<uint32_t, 26> clear{};
  std::array<ContractCache::Witness, 26> witness{};
  FreshMemory() { blocker.fill(-1); }
  CandidateMemory memory() { return {blocker, clear, witness}; }
};

// Whether contract_step, from `state`, lets vertex v's move wait (ContractState::undone_at).
bool move_waits(const ContractState& state, int v) {
  return state.undone_at.size() == state.net.V.size() && state.undone_step == state.step &&
         !std::isnan(state.undone_at[v].x()) &&
         ring_sum(state.net.V, *state.topology, v) == state.undone_at[v];
}

// The model point nearest p and its squared distance (infinite: no model), as the cache keeps it.
std::pair<Vec3, double> nearest_model_point(const TriangleBvh& model, const Vec3& p) {
  const TriangleBvh::Closest c = model.closest_point(p);
  return {c.point, c.face < 0 ? std::numeric_limits<double>::infinity() : c.distance_sq};
}

}  // namespace

double net_energy(const Mesh& net, const std::vector<std::vector<int>>& neighbours, double alpha) {
  double e = 0;
  for (size_t v = 0; v < net.V.size(); ++v) {
    if (neighbours[v].empty()) continue;
    e += vertex_energy(net.V[v], ring_box(net, neighbours[v]), alpha);
  }
  return e;
}

double contraction_energy(const Mesh& net, const NetTopology& topology, const TriangleBvh& model,
                          const ContractOptions& options) {
  double e = net_energy(net, topology.neighbours, options.alpha);
  const double beta = options.attraction_or_default();
  if (beta > 0) {
    std::vector<double> d2(net.V.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (long v = 0; v < static_cast<long>(net.V.size()); ++v) {
      d2[v] = model.closest_point(net.V[v]).distance_sq;
    }
    e += beta * attraction_sum(d2);
  }
  return e;
}

ContractState contract_begin(const Mesh& net, const TriangleBvh& model,
                             const ContractOptions& options, double diagonal,
                             double relative_clearance) {
  ContractState s;
  s.net = net;
  auto topo = std::make_shared<NetTopology>();
  topo->neighbours = vertex_neighbours(net);
  topo->faces = vertex_faces(net);
  s.topology = topo;
  const double clearance = relative_clearance * diagonal;
  s.step = options.step * diagonal;
  if (options.collision == Collision::Strict) s.step = std::min(s.step, clearance);
  reset_cache(s.cache, net, *topo, model, options, diagonal, clearance);
  double e = net_energy(net, topo->neighbours, options.alpha);
  const double beta = options.attraction_or_default();
  if (beta > 0) e += beta * attraction_sum(s.cache.closest_sq);
  s.start_energy = s.energy = s.best_energy = e;
  return s;
}

ContractStepResult contract_step(ContractState& state, const TriangleBvh& model,
                                 const ContractOptions& options, double diagonal,
                                 double relative_clearance) {
  ContractStepResult result;
  if (state.converged) {
    result.energy = state.energy;
    result.converged = true;
    return result;
  }
  Mesh& net = state.net;
  const NetTopology& topo = *state.topology;
  ContractCache& cache = state.cache;
  const int n = static_cast<int>(net.V.size());
  const double clearance = relative_clearance * diagonal;
  const double min_area = min_face_area(diagonal);
  const double delta = state.step;
  const double beta = options.attraction_or_default();
  const bool attract = beta > 0;
  const bool strict = options.collision == Collision::Strict;
  const auto& dirs = grid_directions();

  // 0. What the last iteration left: vertices whose neighbourhood moved since their choice was
  // made (or whose choice was made with another delta) choose again; the rest keep it, which is
  // what they would choose again.
  if (!cache_fits(cache, net, topo, model, options, diagonal, clearance)) {
    reset_cache(cache, net, topo, model, options, diagonal, clearance);
  }
  std::vector<char> shifted(n, 0);
  std::vector<int> shifted_list;
  for (int v = 0; v < n; ++v) {
    if (!same_point(net.V[v], cache.at[v])) {
      shifted[v] = 1;
      shifted_list.push_back(v);
    }
  }
  std::vector<int> todo;
  for (int v = 0; v < n; ++v) {
    bool stale = !(cache.flags[v] & kValid) || cache.step != delta || shifted[v];
    for (int j : topo.neighbours[v]) stale = stale || shifted[j];
    if (stale) todo.push_back(v);
  }
  if (attract) update_closest(cache, model, net, shifted_list, false);
  for (int v : shifted_list) {
    cache.at[v] = net.V[v];
    forget_blockers(cache, net, topo, v);
  }
  if (cache.step != delta) {
    for (auto& b : cache.blocker) b.fill(-1);
    for (auto& c : cache.clear) c.fill(0);
  }

  // 1. Each vertex picks its move, reading the current positions only.
  // Far from the model nothing needs testing: if a vertex is further from the model than the
  // reach of its faces (its longest edge plus a move) plus the clearance, every candidate passes.
  // `room[v]` is that slack (negative: test each candidate).
  // With attraction, the closest model point stands in for the model in beta * d(x)^2 over the
  // candidates: beta * |x - closest|^2 (exact to first order in delta).
#pragma omp parallel for schedule(dynamic, 8)
  for (long i = 0; i < static_cast<long>(todo.size()); ++i) {
    const int v = todo[i];
    const double room =
        vertex_room(net, topo, model, v, delta, clearance, attract ? cache.closest_sq[v] : -1.0);
    const VertexChoice c = choose_move(
        net, topo, model, v, delta, room, attract ? &cache.closest[v] : nullptr, options, clearance,
        min_area, {cache.blocker[v], cache.clear[v], cache.witness[v]});
    cache.room[v] = room;
    cache.dir[v] = static_cast<signed char>(c.dir);
    cache.flags[v] = c.flags;
  }
  cache.step = delta;

  // 2. Apply all moves together; in strict mode undo the ones that conflict until consistent.
  std::vector<char> moves(n, 0);
  const std::vector<Vec3> previous = net.V;
  // A move the joint check undid, in the same neighbourhood at the same delta, would mostly be
  // undone again, at the cost of the check (on thin parts, half the vertices every iteration):
  // it waits until its neighbourhood or delta changes.
  if (state.undone_at.size() != net.V.size() || state.undone_step != delta) {
    state.undone_at.assign(n, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
    state.undone_step = delta;
  }
  for (int v = 0; v < n; ++v) {
    if (cache.dir[v] < 0) continue;
    if (!std::isnan(state.undone_at[v].x())) {
      if (ring_sum(previous, topo, v) == state.undone_at[v]) continue;
      state.undone_at[v].x() = std::numeric_limits<double>::quiet_NaN();
    }
    moves[v] = 1;
    net.V[v] = previous[v] + delta * dirs[cache.dir[v]];
  }
  if (strict) {
    result.rejected = undo_conflicting_moves(net, topo, previous, moves, cache.flags, cache.room,
                                             model, clearance, min_area,
                                             tan_min_angle(options), cache.self);
    for (int v = 0; v < n; ++v) {
      if (cache.dir[v] >= 0 && !moves[v] && std::isnan(state.undone_at[v].x())) {
        state.undone_at[v] = ring_sum(previous, topo, v);
      }
    }
  }

  std::vector<int> moved_list;
  for (int v = 0; v < n; ++v) {
    if ((cache.flags[v] & kBlocked) && !moves[v]) ++result.blocked;
    if (!moves[v]) continue;
    moved_list.push_back(v);
    ++result.moved;
    result.max_move = std::max(result.max_move, (net.V[v] - previous[v]).norm());
  }

  // 3. The cache follows the moves: choices near a moved vertex are stale, closest points move.
  for (int v : moved_list) {
    cache.at[v] = net.V[v];
    cache.flags[v] &= ~kValid;
    for (int j : topo.neighbours[v]) cache.flags[j] &= ~kValid;
    forget_blockers(cache, net, topo, v);
  }
  if (attract) update_closest(cache, model, net, moved_list, true);

  // 4. Bookkeeping and the stopping rule.
  ++state.iteration;
  state.energy = net_energy(net, topo.neighbours, options.alpha);
  if (attract) state.energy += beta * attraction_sum(cache.closest_sq);
  result.energy = state.energy;
  const double progress = options.threshold * state.start_energy;
  if (state.energy < state.best_energy - progress) {
    state.best_energy = state.energy;
    state.stall = 0;
  } else {
    ++state.stall;
  }
  const bool settled = result.moved == 0 || state.stall >= options.patience ||
                       state.energy < options.threshold * state.start_energy;
  if (settled) {
    if (state.step * 0.5 >= options.min_step * diagonal * (1 - 1e-12)) {
      state.step *= 0.5;
      state.stall = 0;
      state.best_energy = state.energy;
      result.halved = true;
    } else {
      state.converged = true;
    }
  }
  if (state.iteration >= options.max_iter_or_default()) state.converged = true;
  result.converged = state.converged;
  return result;
}

}  // namespace autocage

namespace autocage {

const char* verdict_name(CandidateVerdict verdict) {
  switch (verdict) {
    case CandidateVerdict::Chosen:
      return "chosen";
    case CandidateVerdict::Passes:
      return "passes";
    case CandidateVerdict::CrossesModel:
      return "crosses the model";
    case CandidateVerdict::TooNear:
      return "closer than the clearance";
    case CandidateVerdict::Folds:
      return "folds the net";
  }
  return "";
}

const char* refusal_name(MoveRefusal refusal) {
  switch (refusal) {
    case MoveRefusal::None:
      return "none";
    case MoveRefusal::CrossesModel:
      return "crosses the model";
    case MoveRefusal::TooNear:
      return "closer than the clearance";
    case MoveRefusal::Folds:
      return "folds the net";
    case MoveRefusal::Undone:
      return "undone by the joint check";
    case MoveRefusal::Waiting:
      return "waiting";
  }
  return "";
}

VertexExplanation explain_vertex(const ContractState& state, const TriangleBvh& model,
                                 const ContractOptions& options, double diagonal,
                                 double relative_clearance, int vertex) {
  const Mesh& net = state.net;
  const NetTopology& topo = *state.topology;
  assert(vertex >= 0 && vertex < static_cast<int>(net.V.size()));
  const int v = vertex;
  const Vec3& x = net.V[v];
  const double delta = state.step;
  const double clearance = relative_clearance * diagonal;
  const double min_area = min_face_area(diagonal);
  const double beta = options.attraction_or_default();
  VertexExplanation out;
  out.vertex = v;
  out.position = x;
  out.delta = delta;
  out.ring = topo.neighbours[v];
  out.attracts = beta > 0;
  double closest_sq = -1;
  if (out.attracts) std::tie(out.anchor, closest_sq) = nearest_model_point(model, x);
  const Vec3* anchor = out.attracts ? &out.anchor : nullptr;
  FreshMemory fresh;
  CandidateMemory memory = fresh.memory();
  const VertexChoice choice =
      fresh_choice(state, model, options, clearance, min_area, v, anchor, closest_sq, memory);
  out.chosen = choice.dir >= 0 ? choice.dir : 26;
  out.waiting = choice.dir >= 0 && move_waits(state, v);

  Candidate& stay = out.candidates[26];
  stay.position = x;
  stay.verdict = choice.dir < 0 ? CandidateVerdict::Chosen : CandidateVerdict::Passes;
  if (out.ring.empty()) {
    out.ring_lo = out.ring_hi = x;
    for (int k = 0; k < 26; ++k) out.candidates[k] = {k, x + delta * grid_directions()[k]};
    return out;
  }
  const RingBox box = ring_box(net, out.ring);
  out.ring_lo = box.lo;
  out.ring_hi = box.hi;
  const CandidateEnergy energy{box, anchor, options.alpha, beta};
  const auto fill = [&](Candidate& c) {
    c.spring = energy.spring(c.position);
    c.attraction = anchor ? energy.attraction(c.position) : 0.0;
    c.total = energy(c.position);
  };
  fill(stay);
  const double gain = min_gain(stay.total, delta);
  const bool strict = options.collision == Collision::Strict;
  const double room = vertex_room(net, topo, model, v, delta, clearance, closest_sq);
  const CandidateTest test{net, topo,      model,    v, strict, room > 0 && strict, clearance,
                           min_area, tan_min_angle(options)};
  int hot = 0;
  for (int k = 0; k < 26; ++k) {
    Candidate& c = out.candidates[k];
    c.direction = k;
    c.position = x + delta * grid_directions()[k];
    fill(c);
    c.improves = c.total < stay.total - gain;
    c.verdict =
        k == choice.dir ? CandidateVerdict::Chosen : test.verdict(k, c.position, memory, hot);
  }
  return out;
}

std::vector<MoveRefusal> iteration_refusals(const ContractState& before, const Mesh& after,
                                            const TriangleBvh& model,
                                            const ContractOptions& options, double diagonal,
                                            double relative_clearance) {
  const int n = static_cast<int>(before.net.V.size());
  assert(after.V.size() == before.net.V.size());
  const double clearance = relative_clearance * diagonal;
  const double min_area = min_face_area(diagonal);
  const bool attract = options.attraction_or_default() > 0;
  std::vector<MoveRefusal> out(n, MoveRefusal::None);
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < n; ++v) {
    Vec3 anchor = Vec3::Zero();
    double closest_sq = -1;
    if (attract) std::tie(anchor, closest_sq) = nearest_model_point(model, before.net.V[v]);
    FreshMemory fresh;
    const VertexChoice c = fresh_choice(before, model, options, clearance, min_area, v,
                                        attract ? &anchor : nullptr, closest_sq, fresh.memory());
    const bool moved = !same_point(after.V[v], before.net.V[v]);
    if (c.dir >= 0 && move_waits(before, v)) {
      out[v] = MoveRefusal::Waiting;
    } else if (c.dir >= 0 && !moved) {
      out[v] = MoveRefusal::Undone;
    } else if (c.refused == CandidateVerdict::CrossesModel) {
      out[v] = MoveRefusal::CrossesModel;
    } else if (c.refused == CandidateVerdict::TooNear) {
      out[v] = MoveRefusal::TooNear;
    } else if (c.refused == CandidateVerdict::Folds) {
      out[v] = MoveRefusal::Folds;
    }
  }
  return out;
}

std::vector<double> vertex_energies(const Mesh& net, const NetTopology& topology,
                                    const TriangleBvh& model, const ContractOptions& options) {
  const double beta = options.attraction_or_default();
  std::vector<double> e(net.V.size(), 0.0);
#pragma omp parallel for schedule(dynamic, 64)
  for (long v = 0; v < static_cast<long>(net.V.size()); ++v) {
    if (!topology.neighbours[v].empty()) {
      e[v] = vertex_energy(net.V[v], ring_box(net, topology.neighbours[v]), options.alpha);
    }
    if (beta > 0) e[v] += beta * nearest_model_point(model, net.V[v]).second;
  }
  return e;
}

}  // namespace autocage
