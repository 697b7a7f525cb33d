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
#include "core/contract.h"

#include <algorithm>
#include <array>
#include <cmath>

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

// Does moving vertex v of `net` to p keep its faces well-formed (not degenerate, not flipped
// by more than ~80 degrees in one move)?
bool faces_stay_sound(const Mesh& net, const std::vector<int>& faces, int v, const Vec3& p,
                      double min_area) {
  for (int f : faces) {
    const Tri& t = net.F[f];
    const Vec3 &a = corner(net, t, 0, v, p), &b = corner(net, t, 1, v, p), &c = corner(net, t, 2, v, p);
    const Vec3 n_new = (b - a).cross(c - a);
    const Vec3 n_old = (net.V[t[1]] - net.V[t[0]]).cross(net.V[t[2]] - net.V[t[0]]);
    if (0.5 * n_new.norm() < min_area) return false;
    if (n_new.dot(n_old) < 0.17 * n_new.norm() * n_old.norm()) return false;
  }
  return true;
}

// The per-vertex test of a candidate position p for vertex v.
bool candidate_allowed(const Mesh& net, const NetTopology& topo, const TriangleBvh& model, int v,
                       const Vec3& p, const ContractOptions& options, double clearance,
                       double min_area) {
  if (options.collision == Collision::Paper) {
    for (int j : topo.neighbours[v]) {
      if (model.segment_hits(p, net.V[j])) return false;
    }
    return true;
  }
  if (!faces_stay_sound(net, topo.faces[v], v, p, min_area)) return false;
  for (int f : topo.faces[v]) {
    const Tri& t = net.F[f];
    if (model.triangle_within(corner(net, t, 0, v, p), corner(net, t, 1, v, p),
                              corner(net, t, 2, v, p), clearance)) {
      return false;
    }
  }
  return true;
}

// Faces of `net` that break validity among `faces` (changed ones): too close to the model,
// degenerate, or meeting another net face. `self` indexes the whole net.
// `room` (per vertex, see contract_step) lets faces far from the model skip the model test.
std::vector<int> invalid_faces(const Mesh& net, const std::vector<int>& faces,
                               const TriangleBvh& model, const TriangleBvh& self,
                               double clearance, double min_area, const std::vector<double>& room) {
  std::vector<char> bad(faces.size(), 0);
#pragma omp parallel for schedule(dynamic, 16)
  for (long i = 0; i < static_cast<long>(faces.size()); ++i) {
    const int f = faces[i];
    const Tri& t = net.F[f];
    const Vec3 &a = net.V[t[0]], &b = net.V[t[1]], &c = net.V[t[2]];
    const bool far = room[t[0]] > 0 && room[t[1]] > 0 && room[t[2]] > 0;
    if (0.5 * (b - a).cross(c - a).norm() < min_area ||
        (!far && model.triangle_within(a, b, c, clearance))) {
      bad[i] = 1;
      continue;
    }
    Aabb box;
    box.extend(a);
    box.extend(b);
    box.extend(c);
    self.for_each_near(box, 0.0, [&](int g) {
      if (g != f && mesh_faces_conflict(net.V, net.F[f], net.F[g])) {
        bad[i] = 1;
        return false;
      }
      return true;
    });
  }
  std::vector<int> out;
  for (size_t i = 0; i < faces.size(); ++i)
    if (bad[i]) out.push_back(faces[i]);
  return out;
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
  if (options.attraction > 0) {
    double d2 = 0;
#pragma omp parallel for reduction(+ : d2)
    for (long v = 0; v < static_cast<long>(net.V.size()); ++v) {
      d2 += model.closest_point(net.V[v]).distance_sq;
    }
    e += options.attraction * d2;
  }
  return e;
}

ContractState contract_begin(const Mesh& net, const TriangleBvh& model,
                             const ContractOptions& options, double diagonal) {
  ContractState s;
  s.net = net;
  auto topo = std::make_shared<NetTopology>();
  topo->neighbours = vertex_neighbours(net);
  topo->faces = vertex_faces(net);
  s.topology = topo;
  const double clearance = options.clearance * diagonal;
  s.step = options.step * diagonal;
  if (options.collision == Collision::Strict) s.step = std::min(s.step, clearance);
  s.start_energy = s.energy = s.best_energy = contraction_energy(net, *topo, model, options);
  return s;
}

ContractStepResult contract_step(ContractState& state, const TriangleBvh& model,
                                 const ContractOptions& options, double diagonal) {
  ContractStepResult result;
  if (state.converged) {
    result.energy = state.energy;
    result.converged = true;
    return result;
  }
  Mesh& net = state.net;
  const NetTopology& topo = *state.topology;
  const int n = static_cast<int>(net.V.size());
  const double clearance = options.clearance * diagonal;
  const double min_area = min_face_area(diagonal);
  const double delta = state.step;
  const auto& dirs = grid_directions();

  // Far from the model nothing needs testing: if a vertex is further from the model than the
  // reach of its faces (its longest edge plus a move) plus the clearance, every candidate passes.
  // `room[v]` is that slack (negative: test each candidate).
  // With attraction, `anchor[v]` is the model point nearest to v: the term beta * |x - anchor|^2
  // stands in for beta * d(x)^2 over the candidates (exact to first order in delta).
  const bool attract = options.attraction > 0;
  std::vector<double> room(n, -1.0);
  std::vector<Vec3> anchor(attract ? n : 0);
#pragma omp parallel for schedule(dynamic, 64)
  for (int v = 0; v < n; ++v) {
    double r = 0;
    for (int j : topo.neighbours[v]) r = std::max(r, (net.V[j] - net.V[v]).norm());
    const double needed = r + 2 * delta * std::sqrt(3.0) + clearance;
    const auto c = model.closest_point(net.V[v], attract ? std::numeric_limits<double>::infinity()
                                                         : needed * needed);
    room[v] = c.face < 0 ? 1.0 : std::sqrt(c.distance_sq) - needed;
    if (attract) anchor[v] = c.point;
  }

  // 1. Each vertex picks its move, reading the current positions only.
  std::vector<Vec3> target(net.V);
  std::vector<char> moves(n, 0), blocked(n, 0);
#pragma omp parallel for schedule(dynamic, 32)
  for (int v = 0; v < n; ++v) {
    const auto& ring = topo.neighbours[v];
    if (ring.empty()) continue;
    const RingBox box = ring_box(net, ring);
    auto energy = [&](const Vec3& x) {
      double e = vertex_energy(x, box, options.alpha);
      if (attract) e += options.attraction * (x - anchor[v]).squaredNorm();
      return e;
    };
    const double e0 = energy(net.V[v]);
    std::array<std::pair<double, int>, 26> ranked;
    for (int k = 0; k < 26; ++k) ranked[k] = {energy(net.V[v] + delta * dirs[k]), k};
    std::sort(ranked.begin(), ranked.end());
    // Only strict improvements: a move must lower E by more than rounding noise.
    const double min_gain = 1e-12 * (e0 + delta * delta);
    const bool free = room[v] > 0 && options.collision == Collision::Strict;
    for (const auto& [e, k] : ranked) {
      if (e >= e0 - min_gain) break;
      const Vec3 p = net.V[v] + delta * dirs[k];
      // A free vertex needs only the shape test; candidate_allowed would repeat it first.
      if (free ? faces_stay_sound(net, topo.faces[v], v, p, min_area)
               : candidate_allowed(net, topo, model, v, p, options, clearance, min_area)) {
        target[v] = p;
        moves[v] = 1;
        break;
      }
      blocked[v] = 1;
    }
  }

  // 2. Apply all moves together; in strict mode undo the ones that conflict until consistent.
  const std::vector<Vec3> previous = net.V;
  net.V = target;
  if (options.collision == Collision::Strict) {
    std::vector<char> face_changed(net.F.size(), 0);
    for (;;) {
      std::fill(face_changed.begin(), face_changed.end(), 0);
      std::vector<int> changed;
      for (int v = 0; v < n; ++v) {
        if (!moves[v]) continue;
        for (int f : topo.faces[v]) {
          if (!face_changed[f]) {
            face_changed[f] = 1;
            changed.push_back(f);
          }
        }
      }
      if (changed.empty()) break;
      const TriangleBvh self(net);
      const std::vector<int> bad = invalid_faces(net, changed, model, self, clearance, min_area, room);
      if (bad.empty()) break;
      // Undo one move per offending face (the highest-numbered vertex, so the result does not
      // depend on the order of the checks): the others may still go, and the loop re-checks.
      for (int f : bad) {
        int undo = -1;
        for (int v : net.F[f]) {
          if (moves[v]) undo = std::max(undo, v);
        }
        if (undo >= 0 && moves[undo]) {
          moves[undo] = 0;
          net.V[undo] = previous[undo];
          ++result.rejected;
        }
      }
    }
  }

  for (int v = 0; v < n; ++v) {
    if (blocked[v] && !moves[v]) ++result.blocked;
    if (!moves[v]) continue;
    ++result.moved;
    result.max_move = std::max(result.max_move, (net.V[v] - previous[v]).norm());
  }

  // 3. Bookkeeping and the stopping rule.
  ++state.iteration;
  state.energy = contraction_energy(net, topo, model, options);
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
  if (state.iteration >= options.max_iter) state.converged = true;
  result.converged = state.converged;
  return result;
}

}  // namespace autocage
