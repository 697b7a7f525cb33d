// Cage decimation by containment-preserving edge collapses (progressive hulls, Sander et al.
// 2000). Collapsing edge (u, v) to a new point w replaces the faces around u and v by a fan
// around w. If w lies on the outer side of the plane of every replaced face, the new fan encloses
// the old surface, so whatever was inside stays inside and keeps at least its distance to the
// cage. Among such w, the one adding the least volume is a linear program: the volume is linear in
// w (its gradient is the vector area of the fan's boundary), the constraints are half-spaces. With
// a dozen planes the optimum is found at a vertex of the feasible region by trying plane triples.
//
// Edges are taken cheapest first from a priority queue with lazy invalidation (a version number
// per vertex); the neighbourhood's costs are recomputed after each collapse.
#include "core/decimate.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "core/geometry.h"

namespace autocage {

namespace {

struct Plane {
  Vec3 n;    // unit outward normal
  double d;  // n . x = d on the plane
};

class CollapseMesh {
 public:
  explicit CollapseMesh(const Mesh& m) : V(m.V), F(m.F), alive(m.F.size(), 1), vf(vertex_faces(m)) {
    version.assign(V.size(), 0);
    vertex_alive.assign(V.size(), 1);
    face_count = static_cast<int>(F.size());
  }

  std::vector<Vec3> V;
  std::vector<Tri> F;
  std::vector<char> alive;
  std::vector<std::vector<int>> vf;
  std::vector<int> version;
  std::vector<char> vertex_alive;
  int face_count = 0;

  std::vector<int> neighbours(int v) const {
    std::vector<int> out;
    for (int f : vf[v]) {
      for (int x : F[f]) {
        if (x != v) out.push_back(x);
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  Mesh compact() const {
    Mesh m;
    std::vector<int> remap(V.size(), -1);
    for (size_t f = 0; f < F.size(); ++f) {
      if (!alive[f]) continue;
      Tri t;
      for (int k = 0; k < 3; ++k) {
        int& r = remap[F[f][k]];
        if (r < 0) {
          r = static_cast<int>(m.V.size());
          m.V.push_back(V[F[f][k]]);
        }
        t[k] = r;
      }
      m.F.push_back(t);
    }
    return m;
  }
};

struct Candidate {
  double cost = std::numeric_limits<double>::infinity();
  Vec3 w = Vec3::Zero();
  bool feasible = false;
};

// The least-volume point outside all planes, or infeasible. `g` is the volume gradient.
Candidate solve_placement(const std::vector<Plane>& planes, const Vec3& g, const Vec3& mid,
                          double scale, const std::vector<Vec3>& fallbacks) {
  const double tol = 1e-9 * scale;
  auto feasible = [&](const Vec3& w) {
    for (const Plane& p : planes) {
      if (p.n.dot(w) < p.d - tol) return false;
    }
    return true;
  };
  Candidate best;
  auto consider = [&](const Vec3& w) {
    if ((w - mid).norm() > 4 * scale || !feasible(w)) return;
    const double cost = g.dot(w - mid);
    // Ties (flat regions) go to the point nearest the edge's midpoint.
    const double tie = 1e-12 * scale * scale * scale;
    if (!best.feasible || cost < best.cost - tie ||
        (cost <= best.cost + tie && (w - mid).squaredNorm() < (best.w - mid).squaredNorm())) {
      best.cost = cost;
      best.w = w;
      best.feasible = true;
    }
  };
  for (const Vec3& w : fallbacks) consider(w);
  const size_t n = planes.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Vec3 nij = planes[i].n.cross(planes[j].n);
      if (nij.squaredNorm() < 1e-12) continue;
      for (size_t k = j + 1; k < n; ++k) {
        const double det = planes[k].n.dot(nij);
        if (std::abs(det) < 1e-6) continue;
        const Vec3 w = (planes[i].d * planes[j].n.cross(planes[k].n) +
                        planes[j].d * planes[k].n.cross(planes[i].n) + planes[k].d * nij) /
                       det;
        consider(w);
      }
    }
  }
  return best;
}

class Decimator {
 public:
  Decimator(const Mesh& cage, const TriangleBvh& model, double clearance,
            const DecimateOptions& options)
      : m_(cage), model_(model), clearance_(clearance), options_(options) {
    scale_ = bounding_box(cage.V).diagonal();
  }

  Mesh run(DecimateStats* stats) {
    for (const auto& e : unique_edges(Mesh{m_.V, m_.F})) push(e[0], e[1]);
    while (m_.face_count > options_.faces && !queue_.empty()) {
      const Entry e = queue_.top();
      queue_.pop();
      if (!m_.vertex_alive[e.u] || !m_.vertex_alive[e.v]) continue;
      if (m_.version[e.u] != e.version_u || m_.version[e.v] != e.version_v) continue;
      if (!collapse(e.u, e.v, e.w)) {
        ++stats_.refused;
        continue;
      }
      ++stats_.collapses;
      stats_.added_volume += e.cost;
    }
    if (stats) *stats = stats_;
    return m_.compact();
  }

 private:
  struct Entry {
    double cost;
    int u, v;
    Vec3 w;
    int version_u, version_v;
    bool operator<(const Entry& o) const { return cost > o.cost; }  // min-heap
  };

  // Faces around u or v, the two faces on edge (u, v), and the link condition.
  bool gather(int u, int v, std::vector<int>& around, int shared[2]) const {
    around = m_.vf[u];
    for (int f : m_.vf[v]) around.push_back(f);
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    int n_shared = 0;
    for (int f : m_.vf[u]) {
      const Tri& t = m_.F[f];
      if (t[0] == v || t[1] == v || t[2] == v) {
        if (n_shared == 2) return false;
        shared[n_shared++] = f;
      }
    }
    if (n_shared != 2) return false;
    // Link condition: u and v have exactly the two opposite vertices as common neighbours.
    const std::vector<int> nu = m_.neighbours(u), nv = m_.neighbours(v);
    std::vector<int> common;
    std::set_intersection(nu.begin(), nu.end(), nv.begin(), nv.end(), std::back_inserter(common));
    return common.size() == 2 && m_.face_count > 4;
  }

  void push(int u, int v) {
    std::vector<int> around;
    int shared[2];
    if (!gather(u, v, around, shared)) return;
    std::vector<Plane> planes;
    planes.reserve(around.size());
    Vec3 g = Vec3::Zero();  // gradient of the volume in w: sum over the new fan of (a x b) / 6
    double old_volume_part = 0;
    // Volumes are taken about the edge's midpoint, not the origin: far from the origin the terms
    // would be huge and their difference lost to rounding.
    const Vec3 mid = 0.5 * (m_.V[u] + m_.V[v]);
    for (int f : around) {
      const Tri& t = m_.F[f];
      const Vec3 &a = m_.V[t[0]], &b = m_.V[t[1]], &c = m_.V[t[2]];
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      if (len > 0) {
        const Vec3 unit = n / len;
        bool duplicate = false;
        for (const Plane& p : planes) {
          if (p.n.dot(unit) > 1 - 1e-10 && std::abs(p.d - unit.dot(a)) < 1e-9 * scale_) duplicate = true;
        }
        if (!duplicate) planes.push_back({unit, unit.dot(a)});
      }
      old_volume_part += (a - mid).dot((b - mid).cross(c - mid)) / 6.0;
      if (f == shared[0] || f == shared[1]) continue;
      // The face survives with u or v replaced by w: volume term (w, p, q) = w . (p x q) / 6.
      int k = (t[0] == u || t[0] == v) ? 0 : (t[1] == u || t[1] == v) ? 1 : 2;
      const Vec3 &p = m_.V[t[(k + 1) % 3]], &q = m_.V[t[(k + 2) % 3]];
      g += (p - mid).cross(q - mid) / 6.0;
    }
    const double edge = (m_.V[u] - m_.V[v]).norm();
    const Candidate c =
        solve_placement(planes, g, mid, std::max(edge, 1e-12 * scale_), {m_.V[u], m_.V[v], mid});
    if (!c.feasible) return;
    const double added = g.dot(c.w - mid) - old_volume_part;
    queue_.push({std::max(0.0, added), u, v, c.w, m_.version[u], m_.version[v]});
  }

  bool collapse(int u, int v, const Vec3& w) {
    std::vector<int> around;
    int shared[2];
    if (!gather(u, v, around, shared)) return false;
    // The new fan: every face around u or v but the two on the edge, with v renamed u and u at w.
    std::vector<std::pair<int, Tri>> fan;
    for (int f : around) {
      if (f == shared[0] || f == shared[1]) continue;
      Tri t = m_.F[f];
      for (int& x : t) {
        if (x == v) x = u;
      }
      fan.push_back({f, t});
    }
    std::vector<Vec3>& V = m_.V;
    const Vec3 old_u = V[u];
    V[u] = w;
    auto restore = [&] {
      V[u] = old_u;
      return false;
    };
    for (const auto& [f, t] : fan) {
      const Tri& old = m_.F[f];
      const Vec3 n_new = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
      const Vec3& a0 = old[0] == u ? old_u : V[old[0]];
      const Vec3& a1 = old[1] == u ? old_u : V[old[1]];
      const Vec3& a2 = old[2] == u ? old_u : V[old[2]];
      const Vec3 n_old = (a1 - a0).cross(a2 - a0);
      if (n_new.dot(n_old) <= 0) return restore();
      if (triangle_min_angle(V[t[0]], V[t[1]], V[t[2]]) * 180.0 / M_PI < options_.min_angle_deg) {
        return restore();
      }
      if (model_.triangle_within(V[t[0]], V[t[1]], V[t[2]], clearance_)) return restore();
    }
    // No new face may meet the rest of the cage (brute force with a box reject: cages are small).
    for (const auto& [f, t] : fan) {
      Aabb box;
      for (int x : t) box.extend(V[x]);
      for (size_t g = 0; g < m_.F.size(); ++g) {
        if (!m_.alive[g] || static_cast<int>(g) == f || g == static_cast<size_t>(shared[0]) ||
            g == static_cast<size_t>(shared[1])) {
          continue;
        }
        bool in_fan = false;
        Tri other = m_.F[g];
        for (const auto& [h, s] : fan) {
          if (h == static_cast<int>(g)) {
            in_fan = true;
            other = s;
          }
        }
        Aabb ob;
        for (int x : other) ob.extend(V[x]);
        if (box_box_distance_sq(box, ob) > 0) continue;
        if (in_fan && static_cast<int>(g) < f) continue;  // each fan pair once
        if (mesh_faces_conflict(V, t, other)) return restore();
      }
    }
    // Commit.
    for (int s : shared) {
      m_.alive[s] = 0;
      for (int x : m_.F[s]) {
        auto& list = m_.vf[x];
        list.erase(std::remove(list.begin(), list.end(), s), list.end());
      }
    }
    m_.face_count -= 2;
    for (const auto& [f, t] : fan) m_.F[f] = t;
    for (int f : m_.vf[v]) {
      if (m_.alive[f]) m_.vf[u].push_back(f);
    }
    std::sort(m_.vf[u].begin(), m_.vf[u].end());
    m_.vf[u].erase(std::unique(m_.vf[u].begin(), m_.vf[u].end()), m_.vf[u].end());
    m_.vf[v].clear();
    m_.vertex_alive[v] = 0;
    // Everything around the new vertex has new costs.
    const std::vector<int> ring = m_.neighbours(u);
    ++m_.version[u];
    for (int x : ring) ++m_.version[x];
    for (int x : ring) push(u, x);
    for (int x : ring) {
      for (int y : m_.neighbours(x)) {
        if (y != u) push(x, y);
      }
    }
    return true;
  }

  CollapseMesh m_;
  const TriangleBvh& model_;
  double clearance_;
  DecimateOptions options_;
  double scale_ = 1;
  std::priority_queue<Entry> queue_;
  DecimateStats stats_;
};

}  // namespace

Mesh decimate_cage(const Mesh& cage, const TriangleBvh& model, double clearance,
                   const DecimateOptions& options, DecimateStats* stats) {
  if (options.faces <= 0 || static_cast<int>(cage.F.size()) <= options.faces) {
    if (stats) *stats = {};
    return cage;
  }
  return Decimator(cage, model, clearance, options).run(stats);
}

}  // namespace autocage
