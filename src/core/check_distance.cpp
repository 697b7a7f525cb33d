// The distances between the cage and the model (docs/cage-quality.md). Absolute here; the report
// divides them by the model's bbox diagonal.
// - Hausdorff cage->model, in one pass: branch and bound over 1:4 subdivisions of the cage's
//   faces. The distance d to the model is 1-Lipschitz and at most the distance to any one model
//   triangle (convex, so largest at a corner of a piece): over a piece with centroid c whose
//   closest model triangle is g, max d <= min(d(c) + R, max over its corners of dist(corner, g)),
//   R the centroid's distance to its farthest corner. The second bound grows only quadratically
//   with the piece where the closest points lie square to it (around an interior maximum), and is
//   0 on a piece lying on the model. The largest d found (at the cage's vertices and the pieces'
//   centroids) is a lower bound L; a piece whose bound exceeds L by more than the tolerance is
//   split, the others are done. The value reported is L: at most the tolerance below the true
//   maximum, never above it. Levels are measured one at a time and decided in order, so the
//   pieces do not depend on the threads. The search starts from pieces of equal area, about
//   `target` of them.
// - Mean distance cage->model: the area-weighted mean of d at the centroids of the final pieces
//   of that search (the midpoint rule).
// - Hausdorff model->cage: closest points on the cage's BVH from the model's vertices and surface
//   samples, of which only the largest is reported. A point located in a group's ball
//   (check_inside.cpp) is within its offset of the centre's distance, and the points that may be
//   the farthest by those bounds are measured exactly. Located by pieces, the points have no
//   bounds: the largest distance of an even subsample of them is the floor, and every group of
//   points that may hold a farther one is measured.
#include "core/check_distance.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "core/geometry.h"

namespace autocage::cage_check {

namespace {

// A face is split evenly at most this many times for the mean (4^8 pieces), and no level of the
// search splits into more than kMaxPieces pieces (then the search stops with what it found,
// which no real cage comes near: a few hundred are usual).
constexpr int kMaxEvenLevel = 8;
constexpr int kMaxPieces = 1 << 20;

// The 1:4 midpoint split of a triangle: the three corner quarters, then the middle one.
std::array<std::array<Vec3, 3>, 4> split_in_four(const std::array<Vec3, 3>& t) {
  const auto& [a, b, c] = t;
  const Vec3 ab = (a + b) / 2, bc = (b + c) / 2, ca = (c + a) / 2;
  return {{{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {bc, ca, ab}}};
}

// A triangle of a subdivided cage face, waiting to be measured.
struct Piece {
  std::array<Vec3, 3> corner;
  double reach;  // an upper bound on its centroid's distance
};

// Exact distances to the cage of those points [begin, end) that may be farther than `floor`:
// a group whose ball about its centre c, of radius r, has dist(c) + r below the floor (with room
// for rounding) holds none.
void measure_farthest(const TriangleBvh& cage_bvh, std::vector<ModelPoint>& points, int begin,
                      int end, double floor, double rounding, std::vector<double>& dist,
                      int depth) {
  if (end - begin > kGroupMin && depth < 64) {
    Aabb box;
    for (int i = begin; i < end; ++i) box.extend(points[i].p);
    const Vec3 centre = box.center();
    double radius_sq = 0;
    for (int i = begin; i < end; ++i) {
      radius_sq = std::max(radius_sq, (points[i].p - centre).squaredNorm());
    }
    const double d = std::sqrt(cage_bvh.closest_point(centre).distance_sq);
    if (d + std::sqrt(radius_sq) + rounding <= floor) return;
    int axis = 0;
    box.extent().maxCoeff(&axis);
    const double split = centre[axis];
    const int mid =
        static_cast<int>(std::partition(points.begin() + begin, points.begin() + end,
                                        [&](const ModelPoint& m) { return m.p[axis] < split; }) -
                         points.begin());
    if (mid > begin && mid < end) {
      if (end - begin > kTaskMin) {
#pragma omp task default(shared)
        measure_farthest(cage_bvh, points, begin, mid, floor, rounding, dist, depth + 1);
        measure_farthest(cage_bvh, points, mid, end, floor, rounding, dist, depth + 1);
#pragma omp taskwait
      } else {
        measure_farthest(cage_bvh, points, begin, mid, floor, rounding, dist, depth + 1);
        measure_farthest(cage_bvh, points, mid, end, floor, rounding, dist, depth + 1);
      }
      return;
    }
  }
  for (int i = begin; i < end; ++i) {
    dist[points[i].index] = std::sqrt(cage_bvh.closest_point(points[i].p).distance_sq);
  }
}

// The farthest of points measured by pieces: a floor from an even subsample of the points, then
// exactly every point that may be farther.
void measure_farthest_after_pieces(const Mesh& model, const std::vector<Vec3>& samples,
                                   const TriangleBvh& cage_bvh, double rounding,
                                   std::vector<double>& dist) {
  std::vector<ModelPoint> points = model_points(model, samples);
  const int nm = static_cast<int>(points.size());
  const int stride = std::max(1, nm / 256);
#pragma omp parallel for schedule(dynamic, 16)
  for (int i = 0; i < nm; i += stride) {
    if (std::isnan(dist[i])) dist[i] = std::sqrt(cage_bvh.closest_point(points[i].p).distance_sq);
  }
  double floor = -kInf;
  for (double d : dist) {
    if (!std::isnan(d)) floor = std::max(floor, d);
  }
#pragma omp parallel if (nm > kParallelMin)
#pragma omp single
  measure_farthest(cage_bvh, points, 0, nm, floor, rounding, dist, 0);
}

// The farthest of points located point by point: the largest lower bound is at most the largest
// distance, so a point whose upper bound is below it (with room for rounding) cannot be the
// farthest, and every point that can be is measured. (The smallest needs no such care: the exact
// minimum is the contact test's.)
void measure_farthest_after_balls(const Mesh& model, const std::vector<Vec3>& samples,
                                  const TriangleBvh& cage_bvh, double rounding, ModelSides& sides) {
  const int nm = static_cast<int>(sides.dist.size());
  double threshold = -kInf;
  for (int i = 0; i < nm; ++i) {
    threshold = std::max(threshold, std::isnan(sides.dist[i]) ? sides.lower[i] : sides.dist[i]);
  }
  std::vector<ModelPoint> open;
  for (int i = 0; i < nm; ++i) {
    if (std::isnan(sides.dist[i]) && sides.upper[i] + rounding > threshold) {
      open.push_back(model_point(model, samples, i));
    }
  }
  const int n = static_cast<int>(open.size());
#pragma omp parallel if (n > kParallelMin)
#pragma omp single
  measure_farthest(cage_bvh, open, 0, n, threshold, rounding, sides.dist, 0);
}

}  // namespace

std::vector<double> vertex_distances(const Mesh& cage, const TriangleBvh& model_bvh) {
  const int n = static_cast<int>(cage.V.size());
  std::vector<double> dist(n, kInf);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int v = 0; v < n; ++v) dist[v] = std::sqrt(model_bvh.closest_point(cage.V[v]).distance_sq);
  return dist;
}

// Faces are split evenly to the density of `target` pieces first, whatever their distance.
CageDistances measure_cage_to_model(const Mesh& cage, const TriangleBvh& model_bvh, int target,
                                    double tolerance, double rounding) {
  CageDistances out;
  const Mesh& model = model_bvh.mesh();
  assert(!model.F.empty());
  const int nf = static_cast<int>(cage.F.size());
  // The cage's vertices first: the farthest point is often one of them, and a good lower bound
  // from the start prunes most pieces at once.
  const std::vector<double> vertex_dist = vertex_distances(cage, model_bvh);
  for (double x : vertex_dist) {
    out.farthest = std::max(out.farthest, x);
    out.nearest = std::min(out.nearest, x);
  }
  // Rounding to powers of 4 may double it, and every piece may need splitting once.
  target = std::min(target, kMaxPieces / 8);
  const double total_area = surface_area(cage);
  std::vector<int> even_level(nf, 0);  // split this often regardless of the bounds
  for (int f = 0; f < nf; ++f) {
    const double share = total_area > 0 ? face_area(cage, f) * target / total_area : 0;
    if (share > 1)
      even_level[f] =
          std::min(kMaxEvenLevel, static_cast<int>(std::lround(std::log(share) / std::log(4.0))));
  }
  // The search starts from the even pieces, each with a bound from its face's corner distances:
  // the mean needs no coarser piece measured, and no coarser piece would prune any of them.
  std::vector<Piece> active;
  std::vector<std::array<Vec3, 3>> split, finer;
  for (int f = 0; f < nf; ++f) {
    const Tri& t = cage.F[f];
    split.assign(1, {cage.V[t[0]], cage.V[t[1]], cage.V[t[2]]});
    for (int level = 0; level < even_level[f]; ++level) {
      finer.clear();
      for (const std::array<Vec3, 3>& piece : split) {
        const auto quarters = split_in_four(piece);
        finer.insert(finer.end(), quarters.begin(), quarters.end());
      }
      std::swap(split, finer);
    }
    for (const std::array<Vec3, 3>& piece : split) {
      const Vec3 centre = (piece[0] + piece[1] + piece[2]) / 3;
      double reach = kInf;
      for (int k = 0; k < 3; ++k) {
        reach = std::min(reach, vertex_dist[t[k]] + (centre - cage.V[t[k]]).norm());
      }
      active.push_back({piece, reach + rounding});
    }
  }
  std::vector<double> dist, bound;
  std::vector<Piece> next;
  double weighted = 0, area_sum = 0;
  while (!active.empty()) {
    const int n = static_cast<int>(active.size());
    dist.assign(n, 0);
    bound.assign(n, 0);
#pragma omp parallel for schedule(dynamic, 64) if (n > kParallelMin / 4)
    for (int i = 0; i < n; ++i) {
      const Piece& piece = active[i];
      const auto& [a, b, c] = piece.corner;
      const Vec3 centre = (a + b + c) / 3;
      TriangleBvh::Closest near;
      if (piece.reach < kInf) near = model_bvh.closest_point(centre, piece.reach * piece.reach);
      if (near.face < 0) near = model_bvh.closest_point(centre);
      dist[i] = std::sqrt(near.distance_sq);
      assert(dist[i] <= piece.reach);  // the reach bounds the centroid's distance: 1-Lipschitz
      const Tri& g = model.F[near.face];
      bound[i] =
          triangle_farthest_bound(a, b, c, dist[i], model.V[g[0]], model.V[g[1]], model.V[g[2]]) +
          rounding;
      assert(bound[i] >= dist[i]);  // g's distance is convex: at most its largest at a corner
    }
    // In order, on one thread: the pieces kept, and so every result, do not depend on the threads.
    for (int i = 0; i < n; ++i) {
      out.farthest = std::max(out.farthest, dist[i]);
      out.nearest = std::min(out.nearest, dist[i]);
    }
    next.clear();
    int open = 0;
    for (int i = 0; i < n; ++i) open += bound[i] > out.farthest + tolerance;
    const bool refine = open <= kMaxPieces / 4;
    for (int i = 0; i < n; ++i) {
      const Piece& piece = active[i];
      const auto& [a, b, c] = piece.corner;
      if (refine && bound[i] > out.farthest + tolerance) {
        // A child's centroid is within |child centroid - centroid| of this centroid's distance.
        const Vec3 centre = (a + b + c) / 3;
        for (const std::array<Vec3, 3>& t : split_in_four(piece.corner)) {
          const double step = ((t[0] + t[1] + t[2]) / 3 - centre).norm();
          next.push_back({t, dist[i] + step + rounding});
        }
      } else {
        const double area = 0.5 * (b - a).cross(c - a).norm();
        weighted += area * dist[i];
        area_sum += area;
      }
    }
    std::swap(active, next);
  }
  out.mean = area_sum > 0 ? weighted / area_sum : kNaN;
  return out;
}

ModelDistances measure_model_to_cage(const Mesh& model, const std::vector<Vec3>& samples,
                                     const TriangleBvh& cage_bvh, double rounding, bool farthest,
                                     ModelSides& sides) {
  assert(sides.dist.size() == model.V.size() + samples.size());
  if (farthest) {
    if (sides.by_pieces) {
      measure_farthest_after_pieces(model, samples, cage_bvh, rounding, sides.dist);
    } else {
      measure_farthest_after_balls(model, samples, cage_bvh, rounding, sides);
    }
  }
  ModelDistances out;
  for (double d : sides.dist) {
    if (std::isnan(d)) continue;
    out.farthest = std::max(out.farthest, d);
    out.nearest = std::min(out.nearest, d);
  }
  return out;
}

}  // namespace autocage::cage_check
