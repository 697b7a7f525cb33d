// The collapse placement's linear program (see collapse_placement.h): the enumeration that
// defines the answer, and the fast search that finds the same answer.
#include "core/collapse_placement.h"

#include <algorithm>
#include <cmath>

namespace autocage {

namespace {

// With fewer planes, trying every triple is as cheap; with more planes near the optimum, too.
constexpr size_t kFewPlanes = 6, kMostTight = 9;

}  // namespace

// The least-volume point outside all planes, or infeasible, by trying every plane triple in
// order. `g` is the volume gradient. It defines the answer; solve_collapse_placement() finds it
// faster.
CollapsePlacement enumerate_collapse_placement(const std::vector<PlacementPlane>& planes,
                                               const Vec3& g, const Vec3& mid, double scale,
                                               const Vec3 (&fallbacks)[3]) {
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
  CollapsePlacement best;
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
  for (const PlacementPlane& p : planes) d_max = std::max(d_max, std::abs(p.d));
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
    const PlacementPlane &a = planes[i], &b = planes[j];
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
          // PlacementPlane k meets the line outside what is left of it: the triple's point fails a
          // plane moved out by the slack, or is out of reach (|n_k . dir| >= 1e-6 here, so t
          // errs by far less than the slack).
          const PlacementPlane& c = planes[k];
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

// The answer of enumerate_collapse_placement(), bit for bit, from a few triples. Say the candidates
// (the fallbacks, then the triples' points in order) are scanned with the tie rule, and R is the
// cost of one candidate the scan takes (in reach and outside every plane). Split the candidates the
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
//    the slack (see enumerate_collapse_placement()) passes through no such candidate.
// 3. The candidates from triples of the planes left, in the enumeration's order, and the
//    fallbacks are scanned, low ones only. A gap candidate, too many planes left, a walk that
//    finds no such vertex (no start, an unbounded edge, a degenerate cycle, a zero multiplier)
//    send the question to enumerate_collapse_placement().
CollapsePlacement solve_collapse_placement(const std::vector<PlacementPlane>& planes, const Vec3& g,
                                           const Vec3& mid, double scale,
                                           const Vec3 (&fallbacks)[3], std::vector<size_t>& tight) {
  const size_t n = planes.size();
  auto every_triple = [&] {
    CollapsePlacement c = enumerate_collapse_placement(planes, g, mid, scale, fallbacks);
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
  for (const PlacementPlane& p : planes) d_max = std::max(d_max, std::abs(p.d));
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
      for (const PlacementPlane& p : planes) up += p.n;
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
      if (nothing_outside(objective, below, below_d)) return CollapsePlacement{};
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
  CollapsePlacement best;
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

bool hull_collapse_point(const std::vector<Vec3>& V, const std::vector<Tri>& F,
                         const std::vector<int>& around, const int (&shared)[2], int u, int v,
                         double scale, Vec3* w) {
  std::vector<PlacementPlane> face_planes(around.size());
  std::vector<char> has(around.size());
  for (size_t i = 0; i < around.size(); ++i) {
    const Tri& t = F[around[i]];
    const Vec3 n = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
    const double len = n.norm();
    has[i] = len > 0;
    if (len > 0) face_planes[i] = {n / len, (n / len).dot(V[t[0]])};
  }
  const Vec3 mid = 0.5 * (V[u] + V[v]);
  std::vector<PlacementPlane> planes;
  std::vector<int> plane_faces;
  Vec3 g;
  double old_volume_part;
  collapse_program(
      V, F, around, shared, u, v, mid, scale,
      [&](int f) -> const PlacementPlane* {
        const size_t i = std::find(around.begin(), around.end(), f) - around.begin();
        return has[i] ? &face_planes[i] : nullptr;
      },
      planes, plane_faces, g, old_volume_part);
  const double edge = std::max((V[u] - V[v]).norm(), 1e-12 * scale);
  const Vec3 fallbacks[3] = {V[u], V[v], mid};
  std::vector<size_t> tight;
  const CollapsePlacement c = solve_collapse_placement(planes, g, mid, edge, fallbacks, tight);
  if (c.feasible) *w = c.w;
  return c.feasible;
}

}  // namespace autocage
