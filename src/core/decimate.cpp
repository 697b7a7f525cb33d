// Cage decimation by containment-preserving edge collapses (progressive hulls, Sander et al.
// 2000). Collapsing edge (u, v) to a new point w replaces the faces around u and v by a fan
// around w. If w lies on the outer side of the plane of every replaced face, the new fan encloses
// the old surface, so whatever was inside stays inside and keeps at least its distance to the
// cage. Among such w, the one adding the least volume is a linear program: the volume is linear in
// w (its gradient is the vector area of the fan's boundary), the constraints are half-spaces. With
// a dozen planes the optimum is found at a vertex of the feasible region: the answer is defined as
// what trying every plane triple gives (ties to the point nearest the edge's midpoint), and is
// found by a simplex walk to the optimal vertex, whose multipliers confine every near-optimal
// point to a tiny box; only the triples of the planes that reach that box are then tried.
//
// Edges are taken cheapest first from a priority queue. Every edge holds one live token: a queued
// entry, priced with its vertices' version numbers, or a parked record (the edge could not
// collapse: no feasible w, or refused). A collapse bumps the versions of the new vertex and its
// ring. The edges at the new vertex are priced at once; the ring's other edges, whose cost moves
// less, are priced again only when their stale entry comes up (an edge touched by many
// collapses is priced once), and parked edges there are queued again.
//
// Dense input (tens of thousands of faces, large exactly coplanar regions) is kept fast by:
// - a bounding volume hierarchy over the live cage faces for the self-intersection test, whose
//   boxes only grow as faces change (a changed face widens the boxes above it) and which is
//   rebuilt whenever half of the faces it was built on have gone; one query per collapse;
// - a flat fast path: when every face around the edge lies in one axis-aligned plane (exactly, as
//   on a voxel shell), w is the edge's midpoint at zero cost without the linear program and, if
//   no new triangle flips, the new fan covers exactly the old faces, so no face of the cage can
//   meet it and the crossing test is skipped (see collapse()); so is it for a collapse onto one
//   end whose other end's faces lie in one such plane (a crease vertex taking a flat neighbour);
// - an edge proven stuck (two faces of its star facing apart) stays parked, unpriced, until one
//   of those faces changes;
// - in the linear program, the walk and the box above (see solve_placement()); where they cannot
//   prove the answer (few planes, no start, a degenerate optimum, a near-tie at its edge), every
//   triple is tried, but a pair of planes whose line has no feasible point within reach skips its
//   triples, and so does a triple whose third plane meets that line outside its feasible part
//   (with a slack far above rounding: the answer is the one trying every triple gives);
// - each face's plane is kept, and computed again only when the face changes;
// - no allocation in the loop: scratch buffers and stamp marks are reused;
// - two threads: a cage of thousands of faces is decimated in two halves at once, each kept to
//   its side of a plane by a band where neither changes anything, then joined and finished as a
//   whole (see decimate_cage).
#include "core/decimate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>

#include "core/geometry.h"

namespace autocage {

namespace {

struct Plane {
  Vec3 n;    // unit outward normal
  double d;  // n . x = d on the plane
};

bool boxes_overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

Aabb triangle_box(const Vec3& a, const Vec3& b, const Vec3& c) {
  Aabb box;
  box.min = a.cwiseMin(b).cwiseMin(c);
  box.max = a.cwiseMax(b).cwiseMax(c);
  return box;
}

// Boxes of the live faces in a hierarchy (median splits, leaves of a few faces) whose node boxes
// only grow: when a face changes, the boxes above it widen until one already holds the new box.
// Dead faces stay in their leaves and are skipped. Rebuilt by the owner when the boxes have grown
// loose.
class FaceTree {
 public:
  void build(const std::vector<Aabb>& boxes, const std::vector<char>& alive) {
    boxes_ = boxes;
    alive_ = &alive;
    items_.clear();
    for (size_t f = 0; f < boxes.size(); ++f) {
      if (alive[f]) items_.push_back(static_cast<int>(f));
    }
    leaf_of_.assign(boxes.size(), -1);
    nodes_.clear();
    centroids_.resize(boxes.size());
    for (int f : items_) centroids_[f] = boxes_[f].center();
    if (!items_.empty()) build_node(0, static_cast<int>(items_.size()), -1);
  }

  const Aabb& box(int f) const { return boxes_[f]; }

  void set_box(int f, const Aabb& box) {
    boxes_[f] = box;
    for (int n = leaf_of_[f]; n >= 0; n = nodes_[n].parent) {
      Aabb& b = nodes_[n].box;
      if ((b.min.array() <= box.min.array()).all() && (box.max.array() <= b.max.array()).all()) {
        break;  // and so do the boxes above
      }
      b.extend(box);
    }
  }

  /// Calls visit(f) for every live face whose box meets `query`; true as soon as a visit is.
  template <class Visit>
  bool any_of(const Aabb& query, Visit&& visit) {
    if (nodes_.empty()) return false;
    stack_.clear();
    stack_.push_back(0);
    while (!stack_.empty()) {
      const int n = stack_.back();
      stack_.pop_back();
      const Node& node = nodes_[n];
      if (!boxes_overlap(node.box, query)) continue;
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const int f = items_[i];
          if ((*alive_)[f] && boxes_overlap(boxes_[f], query) && visit(f)) return true;
        }
      } else {
        stack_.push_back(node.right);
        stack_.push_back(n + 1);
      }
    }
    return false;
  }

 private:
  struct Node {
    Aabb box;
    int first = 0;   // leaf: first index into items_
    int count = 0;   // leaf: number of faces; 0 for an inner node
    int right = -1;  // inner: the right child (the left one follows the node)
    int parent = -1;
  };

  int build_node(int begin, int end, int parent) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_[index].parent = parent;
    Aabb box, centres;
    for (int i = begin; i < end; ++i) {
      box.extend(boxes_[items_[i]]);
      centres.extend(centroids_[items_[i]]);
    }
    nodes_[index].box = box;
    if (end - begin <= kLeafSize) {
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      for (int i = begin; i < end; ++i) leaf_of_[items_[i]] = index;
      return index;
    }
    int axis;
    centres.extent().maxCoeff(&axis);
    const int middle = (begin + end) / 2;
    std::nth_element(items_.begin() + begin, items_.begin() + middle, items_.begin() + end,
                     [&](int a, int b) {
                       const double ca = centroids_[a][axis], cb = centroids_[b][axis];
                       return ca < cb || (ca == cb && a < b);
                     });
    build_node(begin, middle, index);
    const int right = build_node(middle, end, index);
    nodes_[index].right = right;
    return index;
  }

  static constexpr int kLeafSize = 4;
  std::vector<Aabb> boxes_;  // by face; may be stale for dead faces
  const std::vector<char>* alive_ = nullptr;
  std::vector<Vec3> centroids_;
  std::vector<int> items_;
  std::vector<int> leaf_of_;
  std::vector<Node> nodes_;
  std::vector<int> stack_;
};

// Marks on vertices or faces that are all cleared at once by moving to a new stamp.
class Marks {
 public:
  explicit Marks(size_t n = 0) : stamp_(n, 0) {}
  void clear() { ++current_; }
  void set(int i) { stamp_[i] = current_; }
  bool test(int i) const { return stamp_[i] == current_; }
  // Sets the mark and says whether it was already set.
  bool test_and_set(int i) {
    const bool was = stamp_[i] == current_;
    stamp_[i] = current_;
    return was;
  }

 private:
  std::vector<unsigned> stamp_;
  unsigned current_ = 1;
};

struct Candidate {
  double cost = std::numeric_limits<double>::infinity();
  Vec3 w = Vec3::Zero();
  bool feasible = false;
  bool every_triple = false;  // solve_placement() tried every triple
};

// The least-volume point outside all planes, or infeasible, by trying every plane triple in
// order. `g` is the volume gradient. It defines the answer; solve_placement() finds it faster.
Candidate enumerate_placement(const std::vector<Plane>& planes, const Vec3& g, const Vec3& mid,
                              double scale, const Vec3 (&fallbacks)[3]) {
  const double tol = 1e-9 * scale;
  // Which plane rejects a point decides nothing but the time: the one that rejected the last
  // point is tried first (neighbouring vertices of the arrangement tend to fail the same plane).
  size_t first = 0;
  auto feasible = [&](const Vec3& w) {
    if (first < planes.size() && planes[first].n.dot(w) < planes[first].d - tol) return false;
    for (size_t p = 0; p < planes.size(); ++p) {
      if (planes[p].n.dot(w) < planes[p].d - tol) {
        first = p;
        return false;
      }
    }
    return true;
  };
  Candidate best;
  // Ties (flat regions) go to the point nearest the edge's midpoint.
  const double tie = 1e-12 * scale * scale * scale;
  const double reach = 4 * scale;
  // |w - mid| > reach without the square root where the squared length settles it either way
  // (the relative margins dwarf rounding), so the answer is the square root's.
  const double far_sq = reach * reach * (1 + 1e-9), near_sq = reach * reach * (1 - 1e-9);
  auto consider = [&](const Vec3& w) {
    const double off_sq = (w - mid).squaredNorm();
    if (off_sq > far_sq || (off_sq >= near_sq && (w - mid).norm() > reach)) return;
    const double cost = g.dot(w - mid);
    const bool better = !best.feasible || cost < best.cost - tie ||
                        (cost <= best.cost + tie && off_sq < (best.w - mid).squaredNorm());
    // The feasibility test (a pass over all planes) only for a point that would win.
    if (!better || !feasible(w)) return;
    best.cost = cost;
    best.w = w;
    best.feasible = true;
  };
  for (const Vec3& w : fallbacks) consider(w);
  const size_t n = planes.size();
  double d_max = 0;
  for (const Plane& p : planes) d_max = std::max(d_max, std::abs(p.d));
  const double slack = 1e-6 * scale + 1e-8 * (3 * d_max + mid.norm());
  const double ball = reach * (1 + 1e-9) + slack;
  // Every triple (i, j, k) puts its point on the line where planes i and j meet. If no point of
  // that line within reach is feasible even for the planes moved out by `slack`, no triple of the
  // pair can give a point that consider() takes: the computed point lies within far less than
  // the slack of the line (its rounding is below 1e-9 of the planes' offsets, divided by
  // |det| >= 1e-6), so it fails a plane by more than the tolerance, or is out of reach. The
  // line is clipped only where its direction is well defined (|n_i x n_j|^2 >= 1e-4), so that its
  // own rounding is as small.
  size_t clip_first[2] = {n, n};
  // The clipped line p + t dir, t in [lo, hi], of the pair being tried, when it is not missed.
  Vec3 p, dir;
  double lo = 0, hi = 0;
  auto line_misses = [&](size_t i, size_t j, const Vec3& nij, double nij_sq) {
    const Plane &a = planes[i], &b = planes[j];
    p = mid +
        ((a.d - a.n.dot(mid)) * b.n.cross(nij) + (b.d - b.n.dot(mid)) * nij.cross(a.n)) / nij_sq;
    const double off_sq = (p - mid).squaredNorm();
    if (off_sq >= ball * ball) return true;
    dir = nij / std::sqrt(nij_sq);
    hi = std::sqrt(ball * ball - off_sq);
    lo = -hi;
    size_t lo_by = n, hi_by = n;
    // n_l . (p + t dir) >= d_l - tol - slack, that is rise + slope t >= 0: true if that empties
    // the interval.
    auto clip = [&](size_t l) {
      const double slope = planes[l].n.dot(dir);
      const double rise = planes[l].n.dot(p) - (planes[l].d - tol - slack);
      if (std::abs(slope) <= 1e-9) return rise + std::abs(slope) * hi < 0;
      const double t = -rise / slope;
      if (slope > 0 && t > lo) {
        lo = t;
        lo_by = l;
      } else if (slope < 0 && t < hi) {
        hi = t;
        hi_by = l;
      }
      return lo > hi;
    };
    // The two planes that emptied the last interval often empty this one: they go first.
    const size_t early[2] = {clip_first[0], clip_first[1]};
    for (size_t l : early) {
      if (l < n && l != i && l != j && clip(l)) return true;
    }
    for (size_t l = 0; l < n; ++l) {
      if (l == i || l == j || l == early[0] || l == early[1]) continue;
      if (clip(l)) {
        clip_first[0] = lo_by;
        clip_first[1] = hi_by;
        return true;
      }
    }
    return false;
  };
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Vec3 nij = planes[i].n.cross(planes[j].n);
      const double nij_sq = nij.squaredNorm();
      if (nij_sq < 1e-12) continue;
      const bool clipped = n - j > 4 && nij_sq >= 1e-4;
      if (clipped && line_misses(i, j, nij, nij_sq)) continue;
      for (size_t k = j + 1; k < n; ++k) {
        const double det = planes[k].n.dot(nij);
        if (std::abs(det) < 1e-6) continue;
        if (clipped) {
          // Plane k meets the line outside what is left of it: the triple's point fails a
          // plane moved out by the slack, or is out of reach (|n_k . dir| >= 1e-6 here, so t
          // errs by far less than the slack).
          const Plane& c = planes[k];
          const double t = (c.d - c.n.dot(p)) / c.n.dot(dir);
          if (t < lo || t > hi) continue;
        }
        const Vec3 w = (planes[i].d * planes[j].n.cross(planes[k].n) +
                        planes[j].d * planes[k].n.cross(planes[i].n) + planes[k].d * nij) /
                       det;
        consider(w);
      }
    }
  }
  return best;
}

// With fewer planes, trying every triple is as cheap; with more planes near the optimum, too.
constexpr size_t kFewPlanes = 6, kMostTight = 9;

// The answer of enumerate_placement(), bit for bit, from a few triples. Say the candidates (the
// fallbacks, then the triples' points in order) are scanned with the tie rule, and R is the cost
// of one candidate the scan takes (in reach and outside every plane). Split the candidates the
// scan takes by cost: low (<= R + tie), gap (up to R + 3 tie) and high. If no gap candidate
// exists, the first low one the scan meets wins over whatever it holds (it is cheaper by more
// than the tie), and no high one wins after it (it is dearer by more than the tie than anything
// held then): the answer is the scan of the low candidates alone. So:
// 1. A simplex walk from a vertex (an end of the edge outside every plane, one reached from
//    above the star, or else an end of the edge below some planes, whose violation the walk
//    lowers first) goes down the feasible region's edges to a vertex whose planes a, b, c have
//    g = sum of lambda_m n_m with every lambda_m > 0; its triple's point gives R. A walk stuck
//    below some planes may prove that no point is outside every plane: then nothing is taken.
// 2. Then for every point x outside the planes with cost below R + 3 tie, sum of lambda_m s_m(x)
//    (s_m = n_m . x - d_m) is that small, which holds each s_m of a, b, c in a tiny interval:
//    x lies in a small box around the vertex. A plane that keeps off the whole box by more than
//    the slack (see enumerate_placement()) passes through no such candidate.
// 3. The candidates from triples of the planes left, in the enumeration's order, and the
//    fallbacks are scanned, low ones only. A gap candidate, too many planes left, a walk that
//    finds no such vertex (no start, an unbounded edge, a degenerate cycle, a zero multiplier)
//    send the question to enumerate_placement().
Candidate solve_placement(const std::vector<Plane>& planes, const Vec3& g, const Vec3& mid,
                          double scale, const Vec3 (&fallbacks)[3], std::vector<size_t>& tight) {
  const size_t n = planes.size();
  auto every_triple = [&] {
    Candidate c = enumerate_placement(planes, g, mid, scale, fallbacks);
    c.every_triple = true;
    return c;
  };
  if (n < kFewPlanes) return every_triple();
  // The enumeration's tolerances and tests, computed as it computes them.
  const double tol = 1e-9 * scale;
  const double tie = 1e-12 * scale * scale * scale;
  const double reach = 4 * scale;
  const double far_sq = reach * reach * (1 + 1e-9), near_sq = reach * reach * (1 - 1e-9);
  double d_max = 0;
  for (const Plane& p : planes) d_max = std::max(d_max, std::abs(p.d));
  const double slack = 1e-6 * scale + 1e-8 * (3 * d_max + mid.norm());
  auto in_reach = [&](const Vec3& w, double off_sq) {
    return !(off_sq > far_sq || (off_sq >= near_sq && (w - mid).norm() > reach));
  };
  size_t first = 0;
  auto feasible = [&](const Vec3& w) {
    if (first < n && planes[first].n.dot(w) < planes[first].d - tol) return false;
    for (size_t p = 0; p < n; ++p) {
      if (planes[p].n.dot(w) < planes[p].d - tol) {
        first = p;
        return false;
      }
    }
    return true;
  };
  auto s = [&](size_t m, const Vec3& x) { return planes[m].n.dot(x) - planes[m].d; };

  // 1. The walk. It starts at an end of the edge outside every plane, on three independent
  // planes through it; else from above the star; else at an end of the edge below some planes.
  size_t basis[3] = {n, n, n};
  auto start_at = [&](const Vec3& w, bool outside) {
    int found = 0;
    for (size_t m = 0; m < n; ++m) {
      const double nw = planes[m].n.dot(w);
      if (outside && nw < planes[m].d - tol) return false;  // feasible()'s test
      if (found == 3 || std::abs(nw - planes[m].d) > slack) continue;
      if (found == 1 && planes[basis[0]].n.cross(planes[m].n).squaredNorm() < 1e-4) continue;
      if (found == 2 &&
          std::abs(planes[m].n.dot(planes[basis[0]].n.cross(planes[basis[1]].n))) < 1e-3) {
        continue;
      }
      basis[found++] = m;
    }
    return found == 3;
  };
  // From above: up along g (the fan's vector area, a mean outer normal) to the lowest point
  // outside every plane, which is on one, then down the cost within that plane to a second, and
  // along their line to a third.
  auto start_above = [&] {
    const double g_norm = g.norm();
    if (!(g_norm > 0)) return false;
    // Up along g, or if a plane faces away from it, along the planes' mean normal.
    Vec3 up = g / g_norm;
    double h = 0;
    auto lift = [&] {
      h = -std::numeric_limits<double>::infinity();
      for (size_t m = 0; m < n; ++m) {
        const double rate = planes[m].n.dot(up);
        if (rate < 1e-3) return false;
        const double hm = -s(m, mid) / rate;
        if (hm > h) {
          h = hm;
          basis[0] = m;
        }
      }
      return true;
    };
    if (!lift()) {
      up = Vec3::Zero();
      for (const Plane& p : planes) up += p.n;
      if (!(up.squaredNorm() > 1e-6)) return false;
      up.normalize();
      if (!lift()) return false;  // a folded star
    }
    Vec3 p = mid + h * up;
    // The first plane met from p along e, but the basis's; n if none.
    auto shoot = [&](const Vec3& e, size_t found) {
      size_t hit = n;
      double t_hit = std::numeric_limits<double>::infinity();
      for (size_t l = 0; l < n; ++l) {
        if (l == basis[0] || (found > 1 && l == basis[1])) continue;
        const double rate = planes[l].n.dot(e);
        if (rate >= -1e-12) continue;
        const double t = std::max(0.0, s(l, p)) / -rate;
        if (t < t_hit) {
          t_hit = t;
          hit = l;
        }
      }
      if (hit < n) p += t_hit * e;
      return hit;
    };
    const Vec3& na = planes[basis[0]].n;
    const Vec3 down = -(g - g.dot(na) * na);
    if (!(down.squaredNorm() > 1e-6 * g_norm * g_norm)) return false;
    basis[1] = shoot(down, 1);
    if (basis[1] == n || na.cross(planes[basis[1]].n).squaredNorm() < 1e-4) return false;
    Vec3 along = na.cross(planes[basis[1]].n);
    if (g.dot(along) > 0) along = -along;
    basis[2] = shoot(along, 2);
    return basis[2] < n;
  };
  if (!start_at(fallbacks[0], true) && !start_at(fallbacks[1], true) && !start_above() &&
      !start_at(fallbacks[0], false) && !start_at(fallbacks[1], false)) {
    return every_triple();
  }
  // The inverse of the matrix whose rows are the basis normals: column m is the edge direction
  // that raises s_m alone, and lambda_m = g . column m.
  Vec3 col[3], x;
  double lambda[3];
  auto factor = [&] {
    const Vec3 &na = planes[basis[0]].n, &nb = planes[basis[1]].n, &nc = planes[basis[2]].n;
    const double det = na.dot(nb.cross(nc));
    if (std::abs(det) < 1e-6) return false;
    col[0] = nb.cross(nc) / det;
    col[1] = nc.cross(na) / det;
    col[2] = na.cross(nb) / det;
    x = planes[basis[0]].d * col[0] + planes[basis[1]].d * col[1] + planes[basis[2]].d * col[2];
    for (int m = 0; m < 3; ++m) lambda[m] = g.dot(col[m]);
    return true;
  };
  // The planes below the vertex, B, sum to o = -sum over B of n_l = sum of lambda_m n_m + r over
  // the basis, every lambda_m >= 0. A point x within reach outside every plane but for the
  // tolerance (s_l(x) >= -tau) has sum over B of s_l(x) = -o . x - sum over B of d_l, which is at
  // most U = -sum of lambda_m (d_m - tau) - r . mid + |r| reach - sum over B of d_l. If U is
  // below -|B| tau, no such point exists: the enumeration takes nothing.
  auto nothing_outside = [&](const Vec3& o, size_t below, double below_d) {
    const double tau = tol + 2 * slack;
    Vec3 r = o;
    double U = -below_d;
    for (int m = 0; m < 3; ++m) {
      r -= lambda[m] * planes[basis[m]].n;
      U -= lambda[m] * (planes[basis[m]].d - tau);
    }
    U += -r.dot(mid) + r.norm() * (reach * (1 + 1e-9) + slack);
    return U < -static_cast<double>(below) * tau;
  };
  // While some planes are below the vertex, the walk lowers their total violation instead of the
  // cost (the objective is minus the sum of their normals), and stops where one of them is met,
  // which then joins the basis. Where their violation cannot go down, it proves that no point is
  // outside every plane.
  bool optimal = false;
  for (size_t step = 0; step < 4 * n && !optimal; ++step) {
    if (!factor()) return every_triple();
    Vec3 objective = Vec3::Zero();
    size_t below = 0;
    double below_d = 0;
    for (size_t l = 0; l < n; ++l) {
      if (l == basis[0] || l == basis[1] || l == basis[2] || !(s(l, x) < -tol)) continue;
      objective -= planes[l].n;
      below_d += planes[l].d;
      ++below;
    }
    if (below > 0) {
      for (int m = 0; m < 3; ++m) lambda[m] = objective.dot(col[m]);
    }
    int out = 0;
    for (int m = 1; m < 3; ++m) {
      if (lambda[m] < lambda[out]) out = m;
    }
    if (lambda[out] >= 0) {
      if (below == 0) {
        optimal = true;
        break;
      }
      if (nothing_outside(objective, below, below_d)) return Candidate{};
      return every_triple();
    }
    // Down the edge that leaves plane `out`, to the first plane above it that it meets or the
    // first plane below it that it reaches.
    const Vec3& e = col[out];
    size_t in = n;
    double t_in = std::numeric_limits<double>::infinity();
    for (size_t l = 0; l < n; ++l) {
      if (l == basis[0] || l == basis[1] || l == basis[2]) continue;
      const double rate = planes[l].n.dot(e);
      const double sl = s(l, x);
      double t;
      if (!(sl < -tol)) {
        if (rate >= -1e-12) continue;
        t = std::max(0.0, sl) / -rate;
      } else {
        if (rate <= 1e-12) continue;
        t = -sl / rate;
      }
      if (t < t_in) {
        t_in = t;
        in = l;
      }
    }
    if (in == n) return every_triple();  // unbounded: the answer is the reach's
    basis[out] = in;
  }
  if (!optimal) return every_triple();
  std::sort(basis, basis + 3);
  if (!factor() || !(std::min({lambda[0], lambda[1], lambda[2]}) > 0)) return every_triple();
  // The vertex as the enumeration computes it; it must be one of its candidates.
  const size_t a = basis[0], b = basis[1], c = basis[2];
  const Vec3 nab = planes[a].n.cross(planes[b].n);
  if (nab.squaredNorm() < 1e-12) return every_triple();
  const double det = planes[c].n.dot(nab);
  if (std::abs(det) < 1e-6) return every_triple();
  const Vec3 w0 = (planes[a].d * planes[b].n.cross(planes[c].n) +
                   planes[b].d * planes[c].n.cross(planes[a].n) + planes[c].d * nab) /
                  det;
  if (!in_reach(w0, (w0 - mid).squaredNorm())) return every_triple();
  // feasible(w0), plane by plane along the way: the basis's planes here, the others below.
  double s0[3];
  for (int m = 0; m < 3; ++m) {
    const double nw = planes[basis[m]].n.dot(w0);
    if (nw < planes[basis[m]].d - tol) return every_triple();
    s0[m] = nw - planes[basis[m]].d;
  }
  const double incumbent = g.dot(w0 - mid);
  const double low = incumbent + tie, high = incumbent + 3 * tie;

  // 2. A candidate x the scan takes at cost <= high has s_m(x) >= -tau for every plane, and
  // g . (x - w0) <= E (the cost's rounding is far below |g| slack). With g = sum of lambda_m n_m
  // up to the residual r, sum of lambda_m (s_m(x) + tau) <= E + |r| |x - w0| + sum of
  // lambda_m (s_m(w0) + tau) =: S, so s_m(x) lies in [-tau, S / lambda_m - tau].
  const double tau = tol + slack;
  const Vec3 r = g - lambda[0] * planes[a].n - lambda[1] * planes[b].n - lambda[2] * planes[c].n;
  double S = 3 * tie + 2 * g.norm() * slack + r.norm() * 2 * (reach + slack);
  for (int m = 0; m < 3; ++m) S += lambda[m] * (std::abs(s0[m]) + tau + slack);
  // y_m = s_m(x) - s_m(w0), and x = w0 + sum of y_m col[m].
  double y_lo[3], y_hi[3];
  for (int m = 0; m < 3; ++m) {
    y_lo[m] = -tau - s0[m];
    y_hi[m] = S / lambda[m] - tau - s0[m];
  }
  tight.clear();
  for (size_t l = 0; l < n; ++l) {
    if (l == a || l == b || l == c) {
      tight.push_back(l);
      continue;
    }
    const double nw = planes[l].n.dot(w0);
    if (nw < planes[l].d - tol) return every_triple();
    double least = nw - planes[l].d;
    for (int m = 0; m < 3; ++m) {
      const double rate = planes[l].n.dot(col[m]);
      least += std::min(rate * y_lo[m], rate * y_hi[m]);
    }
    // A triple's point lies within far less than the slack of its planes.
    if (!(least > 2 * slack)) tight.push_back(l);
    if (tight.size() > kMostTight) return every_triple();
  }

  // 3. The scan of the low candidates.
  Candidate best;
  bool gap = false;
  auto consider = [&](const Vec3& w) {
    const double off_sq = (w - mid).squaredNorm();
    if (!in_reach(w, off_sq)) return;
    const double cost = g.dot(w - mid);
    if (cost > high) return;
    if (cost > low) {
      gap = gap || feasible(w);
      return;
    }
    const bool better = !best.feasible || cost < best.cost - tie ||
                        (cost <= best.cost + tie && off_sq < (best.w - mid).squaredNorm());
    if (!better || !(w == w0 || feasible(w))) return;  // w0 is outside every plane
    best.cost = cost;
    best.w = w;
    best.feasible = true;
  };
  for (const Vec3& w : fallbacks) consider(w);
  const size_t t = tight.size();
  for (size_t ii = 0; ii < t; ++ii) {
    const size_t i = tight[ii];
    for (size_t jj = ii + 1; jj < t; ++jj) {
      const size_t j = tight[jj];
      const Vec3 nij = planes[i].n.cross(planes[j].n);
      if (nij.squaredNorm() < 1e-12) continue;
      for (size_t kk = jj + 1; kk < t; ++kk) {
        const size_t k = tight[kk];
        const double det_ijk = planes[k].n.dot(nij);
        if (std::abs(det_ijk) < 1e-6) continue;
        const Vec3 w = (planes[i].d * planes[j].n.cross(planes[k].n) +
                        planes[j].d * planes[k].n.cross(planes[i].n) + planes[k].d * nij) /
                       det_ijk;
        consider(w);
      }
    }
  }
  if (gap || !best.feasible) return every_triple();
  return best;
}

// Where a decimator may change the cage: the points strictly between lo and hi along one axis
// (axis -1: everywhere).
struct Region {
  int axis = -1;
  double lo = 0, hi = 0;
  bool holds(const Vec3& p) const { return axis < 0 || (p[axis] > lo && p[axis] < hi); }
};

// Cages with this many edges or more have their edges first priced in threads.
constexpr long kParallelPricing = 1024;

// Cages of this many faces or more are decimated in two halves at once (see decimate_cage).
constexpr int kSplitFaces = 2000;
// The band between the halves, relative to the cage's diagonal, where neither half changes a
// face.
constexpr double kSplitBand = 1e-3;
// How much of its share of the collapses each half makes; the joined cage makes the rest.
constexpr double kSplitShare = 0.9;

class Decimator {
 public:
  Decimator(const Mesh& cage, const DecimateOptions& options)
      : V_(cage.V),
        F_(cage.F),
        alive_(cage.F.size(), 1),
        vf_(vertex_faces(cage)),
        version_(cage.V.size(), 0),
        vertex_alive_(cage.V.size(), 1),
        face_count_(static_cast<int>(cage.F.size())),
        options_(options),
        link_marks_(cage.V.size()),
        set_marks_(cage.V.size()),
        seen_marks_(cage.V.size()),
        fan_marks_(cage.F.size()),
        parked_at_(cage.V.size()),
        face_version_(cage.F.size(), 0),
        priced_all_at_(cage.V.size(), -1) {
    scale_ = bounding_box(cage.V).diagonal();
    tan_min_angle_ = std::tan(std::clamp(options_.min_angle_deg, 0.0, 89.0) * M_PI / 180.0);
    face_plane_.resize(F_.size());
    has_plane_.resize(F_.size());
    for (size_t f = 0; f < F_.size(); ++f) set_face_plane(static_cast<int>(f));
    rebuild_tree();
  }

  // Collapses may only move and join vertices strictly inside `region` (see decimate_cage).
  void restrict_to(const Region& region) { region_ = region; }

  Mesh run(DecimateStats* stats) {
    collapse_to(options_.faces, stats);
    return compact();
  }

  // Collapses cheapest first until at most `stop` faces are left or nothing can collapse.
  void collapse_to(int stop, DecimateStats* stats) {
    const std::vector<std::array<int, 2>> edges = unique_edges(Mesh{V_, F_});
    std::vector<Entry> storage;
    storage.reserve(4 * edges.size());
    queue_ = std::priority_queue<Entry>(std::less<Entry>(), std::move(storage));
    // The first pricing of every edge reads the untouched cage: in threads, queued in order.
    {
      std::vector<Pricing> priced(edges.size());
      const long n = static_cast<long>(edges.size());
#pragma omp parallel if (n >= kParallelPricing)
      {
        Scratch scratch;
#pragma omp for schedule(static)
        for (long i = 0; i < n; ++i) priced[i] = price(edges[i][0], edges[i][1], scratch);
      }
      for (long i = 0; i < n; ++i) apply(edges[i][0], edges[i][1], priced[i]);
    }
    while (face_count_ > stop && !queue_.empty()) {
      const Entry e = queue_.top();
      queue_.pop();
      if (!vertex_alive_[e.u] || !vertex_alive_[e.v]) continue;  // the edge is gone
      if (version_[e.u] != e.version_u || version_[e.v] != e.version_v) {
        // Its neighbourhood changed since it was priced: price it again, put it back, unless a
        // newer entry replaced it when all edges at one of its ends were priced.
        if (e.epoch >= priced_all_at_[e.u] && e.epoch >= priced_all_at_[e.v]) push(e.u, e.v);
        continue;
      }
      if (!collapse(e.u, e.v, e.w, e.flat)) {
        ++stats_.refused;
        park(e.u, e.v);
        continue;
      }
      ++stats_.collapses;
      stats_.added_volume += e.cost;
      if (face_count_ <= tree_faces_ / 2) rebuild_tree();
    }
    if (stats) *stats = stats_;
  }

  // The cage that decimators `below` and `above`, run on copies of `cage` restricted to the two
  // sides of a plane, leave together: each side's vertices and faces as its decimator left them.
  // A face one side changed had all its vertices inside that side's region, so the other side
  // left it as it was.
  static Mesh join(const Mesh& cage, const Decimator& below, const Decimator& above) {
    Mesh m;
    std::vector<int> remap(cage.V.size(), -1);
    for (size_t f = 0; f < cage.F.size(); ++f) {
      const bool by_below = !below.alive_[f] || below.F_[f] != cage.F[f];
      const Decimator& side = by_below ? below : above;
      if (!side.alive_[f]) continue;
      Tri t;
      for (int k = 0; k < 3; ++k) {
        const int x = side.F_[f][k];
        int& r = remap[x];
        if (r < 0) {
          r = static_cast<int>(m.V.size());
          m.V.push_back(below.region_.holds(cage.V[x]) ? below.V_[x] : above.V_[x]);
        }
        t[k] = r;
      }
      m.F.push_back(t);
    }
    return m;
  }

 private:
  struct Entry {
    double cost;
    Vec3 w;
    int u, v;
    int version_u, version_v;
    int epoch;  // collapses made when it was priced
    bool flat;  // the collapse leaves the surface as it was (a flat star, or a flat half-edge)
    bool operator<(const Entry& o) const { return cost > o.cost; }  // min-heap
  };

  static bool has(const Tri& t, int x) { return t[0] == x || t[1] == x || t[2] == x; }

  // The plane of face f (unit outward normal), kept for pricing; none for a degenerate face.
  void set_face_plane(int f) {
    const Tri& t = F_[f];
    const Vec3 &a = V_[t[0]], &b = V_[t[1]], &c = V_[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    has_plane_[f] = len > 0;
    if (len > 0) {
      const Vec3 unit = n / len;
      face_plane_[f] = {unit, unit.dot(a)};
    }
  }

  void rebuild_tree() {
    std::vector<Aabb> boxes(F_.size());
    for (size_t f = 0; f < F_.size(); ++f) {
      if (alive_[f]) boxes[f] = triangle_box(V_[F_[f][0]], V_[F_[f][1]], V_[F_[f][2]]);
    }
    tree_.build(boxes, alive_);
    tree_faces_ = face_count_;
  }

  // The faces around u or v, once each, into `around`, and the two faces on edge (u, v) into
  // `shared`; false if the edge is not on exactly two faces.
  bool gather(int u, int v, std::vector<int>& around, int (&shared)[2]) const {
    around.clear();
    int n_shared = 0;
    for (int f : vf_[u]) {
      around.push_back(f);
      if (has(F_[f], v)) {
        if (n_shared == 2) return false;
        shared[n_shared++] = f;
      }
    }
    if (n_shared != 2) return false;
    for (int f : vf_[v]) {
      if (!has(F_[f], u)) around.push_back(f);
    }
    return true;
  }

  // The link condition: u and v have exactly the two opposite vertices as common neighbours.
  // Costs are computed without it: it only decides at collapse time, and the edge is tried again
  // when its neighbourhood changes.
  bool link_holds(int u, int v) {
    link_marks_.clear();
    for (int f : vf_[u]) {
      for (int x : F_[f]) link_marks_.set(x);
    }
    seen_marks_.clear();
    int common = 0;
    for (int f : vf_[v]) {
      for (int x : F_[f]) {
        if (x != u && x != v && link_marks_.test(x) && !seen_marks_.test_and_set(x)) ++common;
      }
    }
    return common == 2 && face_count_ > 4;
  }

  // Do `faces` all lie in one axis-aligned plane through p, all facing the same way? Exact
  // coordinate equality: a midpoint of two of their vertices lies exactly in the plane too.
  bool in_one_plane(const std::vector<int>& faces, const Vec3& p) const {
    for (int k = 0; k < 3; ++k) {
      int sign = 0;
      bool flat = true;
      for (int f : faces) {
        const Tri& t = F_[f];
        const Vec3 &a = V_[t[0]], &b = V_[t[1]], &c = V_[t[2]];
        if (a[k] != p[k] || b[k] != p[k] || c[k] != p[k]) {
          flat = false;
          break;
        }
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        const double n = (b[k1] - a[k1]) * (c[k2] - a[k2]) - (b[k2] - a[k2]) * (c[k1] - a[k1]);
        const int s = n > 0 ? 1 : n < 0 ? -1 : 0;
        if (s == 0 || (sign != 0 && s != sign)) {
          flat = false;
          break;
        }
        sign = s;
      }
      if (flat) return true;
    }
    return false;
  }

  // Is an angle of triangle (a, b, c) below the minimum? (alpha < min, both in [0, pi) with min
  // acute, is cos alpha > 0 and tan alpha < tan min: no inverse trigonometry.)
  bool has_small_angle(const Vec3& a, const Vec3& b, const Vec3& c) const {
    auto small = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
      const Vec3 e = q - p, f = r - p;
      const double dot = e.dot(f);
      return dot > 0 && e.cross(f).norm() < tan_min_angle_ * dot;
    };
    return small(a, b, c) || small(b, c, a) || small(c, a, b);
  }

  // An edge that cannot collapse now waits, off the queue, until its neighbourhood changes.
  // A parked edge may keep a proof that it cannot collapse: two faces of its star whose planes
  // face apart with nothing outside both (see push()). While neither face changes, the proof holds
  // however the rest of the star changes, and the edge stays parked without being priced.
  void park(int u, int v, int proof_f = -1, int proof_g = -1) {
    const int record = static_cast<int>(parked_.size());
    Parked p{u, v, false, proof_f, proof_g, 0, 0};
    if (proof_f >= 0) {
      p.version_f = face_version_[proof_f];
      p.version_g = face_version_[proof_g];
    }
    parked_.push_back(p);
    parked_at_[u].push_back(record);
    parked_at_[v].push_back(record);
  }

  // Prices the parked edges at x again (each record once, though both ends list it).
  void unpark(int x, bool price) {
    unparking_.swap(parked_at_[x]);
    parked_at_[x].clear();
    for (int record : unparking_) {
      Parked& p = parked_[record];
      if (p.done) continue;
      p.done = true;
      if (!price || !vertex_alive_[p.u] || !vertex_alive_[p.v]) continue;
      if (p.proof_f >= 0 && alive_[p.proof_f] && alive_[p.proof_g] &&
          face_version_[p.proof_f] == p.version_f && face_version_[p.proof_g] == p.version_g) {
        park(p.u, p.v, p.proof_f, p.proof_g);  // p may move: parked_ grows
        continue;
      }
      push(p.u, p.v);
    }
    unparking_.clear();
  }

  // What pricing an edge decides: queue it with its entry, or park it (with a proof, or not).
  struct Pricing {
    Entry entry{0.0, Vec3::Zero(), -1, -1, 0, 0, 0, false};
    bool queue = false;
    int proof_f = -1, proof_g = -1;
  };
  // Buffers for pricing, one set per thread.
  struct Scratch {
    std::vector<int> around;
    int shared[2] = {-1, -1};
    std::vector<Plane> planes;
    std::vector<int> plane_faces;  // the face each plane came from
    std::vector<size_t> tight;     // planes near the optimum
  };

  // Prices edge (u, v) and queues it, or parks it if it cannot collapse.
  void push(int u, int v) { apply(u, v, price(u, v, scratch_)); }

  void apply(int u, int v, const Pricing& p) {
    if (p.queue) {
      queue_.push(p.entry);
    } else {
      park(u, v, p.proof_f, p.proof_g);
    }
  }

  // Reads the cage only, so edges can be priced in threads.
  Pricing price(int u, int v, Scratch& s) const {
    Pricing out;
    auto queue = [&](double cost, const Vec3& w, bool flat) {
      out.queue = true;
      out.entry = {cost, w, u, v, version_[u], version_[v], epoch_, flat};
      return out;
    };
    auto park_with = [&](int f, int g) {
      out.proof_f = f;
      out.proof_g = g;
      return out;
    };
    if (!region_.holds(V_[u]) || !region_.holds(V_[v])) return out;
    if (!gather(u, v, s.around, s.shared)) return out;
    const Vec3 mid = 0.5 * (V_[u] + V_[v]);
    if (in_one_plane(s.around, V_[u])) {
      // The linear program's answer on a single plane: the volume is the same everywhere on it
      // (zero added), and ties go to the midpoint.
      return queue(0.0, mid, true);
    }
    std::vector<Plane>& planes = s.planes;
    std::vector<int>& plane_faces = s.plane_faces;
    planes.clear();
    plane_faces.clear();
    Vec3 g = Vec3::Zero();  // gradient of the volume in w: sum over the new fan of (a x b) / 6
    double old_volume_part = 0;
    // Volumes are taken about the edge's midpoint, not the origin: far from the origin the terms
    // would be huge and their difference lost to rounding.
    for (int f : s.around) {
      const Tri& t = F_[f];
      const Vec3 &a = V_[t[0]], &b = V_[t[1]], &c = V_[t[2]];
      if (has_plane_[f]) {
        const Plane& plane = face_plane_[f];
        bool duplicate = false;
        for (const Plane& p : planes) {
          if (std::abs(p.d - plane.d) < 1e-9 * scale_ && p.n.dot(plane.n) > 1 - 1e-10) {
            duplicate = true;
            break;
          }
        }
        if (!duplicate) {
          planes.push_back(plane);
          plane_faces.push_back(f);
        }
      }
      const Vec3 am = a - mid, bm = b - mid, cm = c - mid;
      old_volume_part += am.dot(bm.cross(cm)) / 6.0;
      if (f == s.shared[0] || f == s.shared[1]) continue;
      // The face survives with u or v replaced by w: volume term (w, p, q) = w . (p x q) / 6,
      // with p and q the corners after w's in the face's order.
      if (t[0] == u || t[0] == v) {
        g += bm.cross(cm) / 6.0;
      } else if (t[1] == u || t[1] == v) {
        g += cm.cross(am) / 6.0;
      } else {
        g += am.cross(bm) / 6.0;
      }
    }
    const double edge = (V_[u] - V_[v]).norm();
    const double scale = std::max(edge, 1e-12 * scale_);
    // Two planes facing apart leave nothing outside both: with n_j ~ -n_i, n_i . w >= d_i and
    // n_j . w >= d_j need d_i - n_i . mid <= -(d_j - n_j . mid) up to the placement's tolerance
    // and the normals' mismatch over its reach (4 edge lengths). The proof spares the program,
    // and keeps the edge parked while both faces stay as they are.
    for (size_t i = 0; i < planes.size(); ++i) {
      for (size_t j = i + 1; j < planes.size(); ++j) {
        const Plane &a = planes[i], &b = planes[j];
        if (a.n.dot(b.n) > -0.5) continue;
        const double gap = (a.d - a.n.dot(mid)) + (b.d - b.n.dot(mid));
        if (gap > 2e-9 * scale + 4 * scale * (a.n + b.n).norm() + 1e-6 * scale) {
          return park_with(plane_faces[i], plane_faces[j]);
        }
      }
    }
    const Vec3 fallbacks[3] = {V_[u], V_[v], mid};
    const Candidate c = solve_placement(planes, g, mid, scale, fallbacks, s.tight);
    if (!c.feasible) return out;
    const double added = g.dot(c.w - mid) - old_volume_part;
    // A half-edge collapse (w at one end) whose other end's faces lie in one axis-aligned plane
    // leaves the surface as it was, as a flat star does (see collapse()): the other end's disk is
    // refanned from a point of its boundary.
    const bool at_u = c.w == V_[u], at_v = c.w == V_[v];
    const bool flat =
        (at_u && in_one_plane(vf_[v], V_[v])) || (at_v && in_one_plane(vf_[u], V_[u]));
    return queue(std::max(0.0, added), c.w, flat);
  }

  bool collapse(int u, int v, const Vec3& w, bool flat) {
    if (!gather(u, v, around_, shared_) || !link_holds(u, v)) return false;
    if (!region_.holds(w)) return false;
    for (int f : around_) {
      for (int x : F_[f]) {
        if (!region_.holds(V_[x])) return false;
      }
    }
    // The new fan: every face around u or v but the two on the edge, with v renamed u and u at w.
    fan_.clear();
    fan_marks_.clear();
    fan_marks_.set(shared_[0]);
    fan_marks_.set(shared_[1]);
    for (int f : around_) {
      if (f == shared_[0] || f == shared_[1]) continue;
      Tri t = F_[f];
      for (int& x : t) {
        if (x == v) x = u;
      }
      fan_.push_back({f, t});
      fan_marks_.set(f);
    }
    const Vec3 old_u = V_[u];
    V_[u] = w;
    auto refuse = [&](int& reason) {
      V_[u] = old_u;
      ++reason;
      return false;
    };
    for (const auto& [f, t] : fan_) {
      const Tri& old = F_[f];
      const Vec3 n_new = (V_[t[1]] - V_[t[0]]).cross(V_[t[2]] - V_[t[0]]);
      const Vec3& a0 = old[0] == u ? old_u : V_[old[0]];
      const Vec3& a1 = old[1] == u ? old_u : V_[old[1]];
      const Vec3& a2 = old[2] == u ? old_u : V_[old[2]];
      const Vec3 n_old = (a1 - a0).cross(a2 - a0);
      if (n_new.dot(n_old) <= 0) return refuse(stats_.refused_shape);
      if (has_small_angle(V_[t[0]], V_[t[1]], V_[t[2]])) return refuse(stats_.refused_shape);
    }
    // On a flat star no new face flipped, so the fan is the cone from w over the star's boundary
    // loop with every triangle turning the same way in the plane: w sees the whole loop, and the
    // fan tiles the very polygon the old faces tiled. The same holds for a flat half-edge
    // collapse, the cone now from a vertex of the removed end's disk over the rest of its
    // boundary (the kept end's faces do not move). The cage as a point set is unchanged, so
    // nothing can meet the new faces that did not meet the old ones (faces beyond the star touch
    // it only at boundary vertices and edges, which the fan keeps), and the fan's faces meet
    // each other only along their shared spokes. The flip and angle tests above still decide:
    // they are what makes the argument hold. Otherwise test: fan against the rest of the cage
    // through the tree, and fan pairs directly (the tree holds their old boxes).
    if (!flat) {
      fan_boxes_.clear();
      Aabb fan_box;
      for (const auto& [f, t] : fan_) {
        fan_boxes_.push_back(triangle_box(V_[t[0]], V_[t[1]], V_[t[2]]));
        fan_box.extend(fan_boxes_.back());
      }
      for (size_t i = 0; i < fan_.size(); ++i) {
        for (size_t j = i + 1; j < fan_.size(); ++j) {
          if (boxes_overlap(fan_boxes_[i], fan_boxes_[j]) &&
              mesh_faces_conflict(V_, fan_[i].second, fan_[j].second)) {
            return refuse(stats_.refused_crossing);
          }
        }
      }
      // Faces beyond the star have not moved, so the tree's boxes hold them; one query for the
      // whole fan, then each fan face against what its own box meets.
      const bool crossing = tree_.any_of(fan_box, [&](int g) {
        if (fan_marks_.test(g)) return false;
        const Aabb& box = tree_.box(g);
        for (size_t i = 0; i < fan_.size(); ++i) {
          if (boxes_overlap(fan_boxes_[i], box) && mesh_faces_conflict(V_, fan_[i].second, F_[g])) {
            return true;
          }
        }
        return false;
      });
      if (crossing) return refuse(stats_.refused_crossing);
    }
    commit(u, v);
    return true;
  }

  // Applies the collapse that collapse() tested. Every edge keeps one live token, a queued entry
  // or a parked record: the edges at u (all of them new or changed) are priced now, superseding
  // their older entries; the ring's other edges are marked stale by their vertices' versions and
  // priced again when they come up; parked edges there are queued again.
  void commit(int u, int v) {
    for (int s : shared_) {
      alive_[s] = 0;
      for (int x : F_[s]) {
        auto& list = vf_[x];
        list.erase(std::find(list.begin(), list.end(), s));
      }
    }
    face_count_ -= 2;
    for (const auto& [f, t] : fan_) {
      F_[f] = t;
      tree_.set_box(f, triangle_box(V_[t[0]], V_[t[1]], V_[t[2]]));
      ++face_version_[f];
      set_face_plane(f);
    }
    // The faces left around v all become u's (none of them had u: those were the shared two).
    vf_[u].insert(vf_[u].end(), vf_[v].begin(), vf_[v].end());
    vf_[v].clear();
    vertex_alive_[v] = 0;
    ring_.clear();
    set_marks_.clear();
    set_marks_.set(u);
    ring_.push_back(u);
    for (int f : vf_[u]) {
      for (int x : F_[f]) {
        if (!set_marks_.test_and_set(x)) ring_.push_back(x);
      }
    }
    for (int x : ring_) ++version_[x];
    // The edges at u change most: price them all now (their older entries are superseded, their
    // parked records dropped). The ring's other edges wait until they come up.
    ++epoch_;
    priced_all_at_[u] = epoch_;
    unpark(u, false);
    for (size_t i = 1; i < ring_.size(); ++i) unpark(ring_[i], true);
    for (size_t i = 1; i < ring_.size(); ++i) push(u, ring_[i]);
  }

  Mesh compact() const {
    Mesh m;
    std::vector<int> remap(V_.size(), -1);
    for (size_t f = 0; f < F_.size(); ++f) {
      if (!alive_[f]) continue;
      Tri t;
      for (int k = 0; k < 3; ++k) {
        int& r = remap[F_[f][k]];
        if (r < 0) {
          r = static_cast<int>(m.V.size());
          m.V.push_back(V_[F_[f][k]]);
        }
        t[k] = r;
      }
      m.F.push_back(t);
    }
    return m;
  }

  // The cage being collapsed: faces keep their index, dead ones are flagged.
  std::vector<Vec3> V_;
  std::vector<Tri> F_;
  std::vector<char> alive_;
  std::vector<std::vector<int>> vf_;  // live faces around each vertex
  std::vector<int> version_;          // bumped whenever a vertex's star changes
  std::vector<char> vertex_alive_;
  int face_count_ = 0;

  DecimateOptions options_;
  Region region_;
  double scale_ = 1;
  double tan_min_angle_ = 0;
  std::priority_queue<Entry> queue_;
  DecimateStats stats_;

  FaceTree tree_;
  int tree_faces_ = 0;  // live faces when the tree was built

  // Scratch, reused by every push and collapse.
  std::vector<int> around_;
  int shared_[2] = {-1, -1};
  Scratch scratch_;
  std::vector<std::pair<int, Tri>> fan_;
  std::vector<Aabb> fan_boxes_;
  std::vector<int> ring_, unparking_;

  Marks link_marks_, set_marks_, seen_marks_, fan_marks_;

  struct Parked {
    int u, v;
    bool done;             // queued again
    int proof_f, proof_g;  // faces that prove the edge cannot collapse, or -1
    int version_f, version_g;
  };
  std::vector<Parked> parked_;
  std::vector<std::vector<int>> parked_at_;  // by vertex, indices into parked_
  std::vector<int> face_version_;
  std::vector<Plane> face_plane_;  // by face, valid where has_plane_
  std::vector<char> has_plane_;
  int epoch_ = 0;                   // collapses made
  std::vector<int> priced_all_at_;  // by vertex: epoch when all its edges were last priced //
                                    // bumped whenever a face changes
};

}  // namespace

namespace detail {

bool place_collapse_vertex(const std::vector<std::pair<Vec3, double>>& planes, const Vec3& g,
                           const Vec3& mid, double scale, const Vec3 (&fallbacks)[3],
                           bool every_triple, Vec3* w, bool* enumerated) {
  std::vector<Plane> p;
  for (const auto& [normal, offset] : planes) p.push_back({normal, offset});
  std::vector<size_t> tight;
  const Candidate c = every_triple ? enumerate_placement(p, g, mid, scale, fallbacks)
                                   : solve_placement(p, g, mid, scale, fallbacks, tight);
  *w = c.w;
  if (enumerated) *enumerated = every_triple || c.every_triple;
  return c.feasible;
}

}  // namespace detail

Mesh decimate_cage(const Mesh& cage, const DecimateOptions& options, DecimateStats* stats) {
  if (options.faces <= 0 || static_cast<int>(cage.F.size()) <= options.faces) {
    if (stats) *stats = {};
    return cage;
  }
  if (static_cast<int>(cage.F.size()) < kSplitFaces) return Decimator(cage, options).run(stats);
  // Two halves at once, then the rest. The vertices below and above the median plane across the
  // longest side are decimated apart, each half by its own decimator on its own copy of the
  // cage, which changes only faces whose vertices all lie on its side of a band around the
  // plane: the faces either half changes are that far from all the faces the other changed, so
  // neither can meet the other's, and each was tested against the rest of the cage as it stays.
  // Each half removes most of its share of the faces to remove (by its share of the faces); the
  // collapses left, across the band among them, are made by one decimator on the joined cage.
  // The result does not depend on the threads.
  const Aabb box = bounding_box(cage.V);
  int axis = 0;
  box.extent().maxCoeff(&axis);
  std::vector<double> coords(cage.V.size());
  for (size_t i = 0; i < cage.V.size(); ++i) coords[i] = cage.V[i][axis];
  const size_t middle = coords.size() / 2;
  std::nth_element(coords.begin(), coords.begin() + middle, coords.end());
  const double split = coords[middle];
  const double band = kSplitBand * box.diagonal();
  const Region regions[2] = {{axis, -std::numeric_limits<double>::infinity(), split - band},
                             {axis, split + band, std::numeric_limits<double>::infinity()}};
  const int n = static_cast<int>(cage.F.size());
  int inside[2] = {0, 0};
  for (const Tri& t : cage.F) {
    for (int side = 0; side < 2; ++side) {
      const Region& r = regions[side];
      if (r.holds(cage.V[t[0]]) && r.holds(cage.V[t[1]]) && r.holds(cage.V[t[2]])) ++inside[side];
    }
  }
  std::unique_ptr<Decimator> halves[2];
  DecimateStats half_stats[2];
#pragma omp parallel for schedule(static, 1)
  for (int side = 0; side < 2; ++side) {
    const double share = static_cast<double>(inside[side]) / n;
    const int remove = static_cast<int>(kSplitShare * share * (n - options.faces));
    halves[side] = std::make_unique<Decimator>(cage, options);
    halves[side]->restrict_to(regions[side]);
    halves[side]->collapse_to(n - remove, &half_stats[side]);
  }
  const Mesh joined = Decimator::join(cage, *halves[0], *halves[1]);
  halves[0].reset();
  halves[1].reset();
  DecimateStats rest;
  Mesh result = Decimator(joined, options).run(&rest);
  if (stats) {
    *stats = rest;
    for (const DecimateStats& h : half_stats) {
      stats->collapses += h.collapses;
      stats->refused += h.refused;
      stats->refused_shape += h.refused_shape;
      stats->refused_crossing += h.refused_crossing;
      stats->added_volume += h.added_volume;
    }
  }
  return result;
}

}  // namespace autocage
