// Checks 6 and 7 (docs/cage-quality.md): the model's vertices, and random points of its surface,
// strictly inside the cage. Inside is defined only when the cage's edges pair up.
// - One point: ray parity against the cage BVH along two fixed skew directions; when they
//   disagree or the point is very near the cage, the exact winding number (the sum of solid
//   angles) decides. A point within on_surface of the cage is on it.
// - By pieces, when the cage keeps more than a rounding distance from every model triangle (the
//   contact test measures that first): each of the model's pieces (faces joined at shared
//   vertices) then lies in one region the cage's surface leaves, so one vertex of each, located
//   as above, tells the side of all its vertices and samples. If a piece is outside, or there are
//   thousands of pieces, every point is located as follows.
// - Point by point, in groups split along their widest axis: the ball about a group's centre
//   with radius the centre's distance to the cage holds no cage point, so the centre's side is the
//   side of every point in it, and their distances are within their offsets of the centre's. Only
//   points near the cage go one by one. Two such balls that overlap join their centres without
//   crossing the cage, so a point (or a group's centre) whose ball overlaps that of the last point
//   located takes its side without casting rays; that last point also bounds the closest-point
//   search (the distance is 1-Lipschitz).
// Groups depend on coordinates only, and every task writes its own points' results, so the
// results do not depend on the threads.
#include "core/check_inside.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <random>

#include "core/check_internal.h"
#include "core/union_find.h"

namespace autocage::cage_check {

namespace {

// Relative to the model's diagonal: model points closer to the cage than this are on its
// boundary; closer than kNearSurface the ray parity is not trusted.
constexpr double kOnSurface = 1e-10;
constexpr double kNearSurface = 1e-6;
// More pieces than this are located point by point: that costs less than one ray cast each.
constexpr int kMostPieces = 4096;

// Two skew unit directions: no axis, face diagonal or simple ratio.
const Vec3 kRayDirs[2] = {Vec3(0.2798, 0.4516, 0.8472).normalized(),
                          Vec3(-0.7313, 0.3951, -0.5559).normalized()};

// distance: of p to the cage surface, absolute. cage_bvh must be over a cage whose edges pair up.
Where locate_point(const TriangleBvh& cage_bvh, const Vec3& p, double distance, double on_surface,
                   double near_surface) {
  if (distance <= on_surface) return Where::OnSurface;
  if (!cage_bvh.bounds().contains(p)) return Where::Outside;
  if (distance > near_surface) {
    // A ray through an edge or a vertex may count a crossing twice or not at all; two skew rays
    // doing so at once would need a contrived point, so their agreement is trusted.
    const int parity = cage_bvh.count_ray_hits(p, kRayDirs[0]) & 1;
    if ((cage_bvh.count_ray_hits(p, kRayDirs[1]) & 1) == parity) {
      return parity ? Where::Inside : Where::Outside;
    }
  }
  // A ray grazed an edge or vertex, or p is too near the surface to trust one: the winding number.
  const long winding = std::lround(cage_bvh.winding_number(p));
  return winding % 2 ? Where::Inside : Where::Outside;
}

// Model points (vertices and surface samples) against the cage, in groups: the ball about a
// group's centre c of radius dist(c, cage) holds no cage point, so every point inside it is on
// c's side of the cage (one connected cage-free region) and its distance is within |p - c| of
// c's. Points outside the ball are split into smaller groups; small groups go point by point.
struct ModelPointQuery {
  const TriangleBvh& cage_bvh;
  bool locate;  // the cage's edges pair up: inside is defined
  double on_surface, near_surface;
  double rounding;  // absolute: covers rounding in centres, radii and distances
  std::vector<ModelPoint>& points;
  // Outputs by ModelPoint::index. dist is NaN where a ball only bounds it in [lower, upper].
  std::vector<double>& dist;
  std::vector<double>& lower;
  std::vector<double>& upper;
  std::vector<Where>& where;
};

// Reorders points [begin, end) into [those keep() says | the others with p[axis] < split | the
// rest], and returns the two boundaries and the tight boxes of the last two parts: one pass.
struct Split {
  int left, right;  // the second part starts at left, the third at right
  Aabb left_box, right_box;
};
template <class Keep>
Split split_points(std::vector<ModelPoint>& points, int begin, int end, Keep&& keep, int axis,
                   double split) {
  Split out;
  int lo = begin, i = begin, hi = end;
  while (i < hi) {
    const Vec3& p = points[i].p;
    if (keep(p)) {
      std::swap(points[lo++], points[i++]);  // what comes back from lo is already in the middle
    } else if (p[axis] < split) {
      out.left_box.extend(p);
      ++i;
    } else {
      out.right_box.extend(p);
      std::swap(points[i], points[--hi]);
    }
  }
  out.left = lo;
  out.right = hi;
  return out;
}

// A point whose side of the cage is known: its cage-free ball (radius its distance d) and that of
// a point p overlapping join them without crossing the cage, so p is on the same side; that saves
// p's ray casts. Also p is at most d + |p - anchor| from the cage, which bounds its search.
struct Anchor {
  Vec3 p;
  double d;
  Where side;  // Inside or Outside
};

// Distance of p to the cage, with the anchor (or null) bounding the search.
double distance_from(const ModelPointQuery& q, const Vec3& p, const Anchor* anchor) {
  TriangleBvh::Closest c;
  if (anchor) {
    const double reach = anchor->d + (p - anchor->p).norm() + q.rounding;
    c = q.cage_bvh.closest_point(p, reach * reach);
  }
  if (c.face < 0) c = q.cage_bvh.closest_point(p);
  return std::sqrt(c.distance_sq);
}

// Does p, at distance d from the cage, share the anchor's side by their overlapping balls?
bool joined(const ModelPointQuery& q, const Vec3& p, double d, const Anchor* anchor) {
  return anchor && d > q.on_surface &&
         (p - anchor->p).norm() < d + anchor->d - 2 * (q.on_surface + q.rounding);
}

// The side of p, at distance d from the cage: the anchor's if their balls overlap.
Where side_from(const ModelPointQuery& q, const Vec3& p, double d, const Anchor* anchor) {
  if (!q.locate) return Where::Inside;
  if (joined(q, p, d, anchor)) return anchor->side;
  return locate_point(q.cage_bvh, p, d, q.on_surface, q.near_surface);
}

// Points [begin, end) of q.points, whose bounding box is `box`; reorders them (deterministically,
// by their coordinates only). anchor: the last point located on the way here, or null.
void locate_group(const ModelPointQuery& q, int begin, int end, const Aabb& box, int depth,
                  const Anchor* anchor) {
  if (end - begin > kGroupMin && depth < 64) {
    const Vec3 centre = box.center();
    const double radius = 0.5 * box.diagonal();
    const double d = distance_from(q, centre, anchor);
    // Points nearer the centre than this are in its cage-free ball, and not on the cage.
    const double reach = d - q.on_surface - q.rounding;
    int axis = 0;
    box.extent().maxCoeff(&axis);
    Split parts;
    if (reach > radius) {
      parts.left = parts.right = end;  // the whole box is in the ball
    } else if (reach > 0.25 * radius) {
      parts = split_points(
          q.points, begin, end,
          [&](const Vec3& p) { return (p - centre).squaredNorm() < reach * reach; }, axis,
          centre[axis]);
    } else {
      parts = split_points(
          q.points, begin, end, [](const Vec3&) { return false; }, axis, centre[axis]);
    }
    // The centre's side when points need it, or when it comes for free: it anchors the rest.
    Anchor here{centre, d, Where::Inside};
    if (q.locate && (parts.left > begin || joined(q, centre, d, anchor))) {
      here.side = side_from(q, centre, d, anchor);
      if (d > q.on_surface) anchor = &here;
    }
    for (int i = begin; i < parts.left; ++i) {
      const int k = q.points[i].index;
      const double offset = (q.points[i].p - centre).norm();
      q.lower[k] = d - offset;
      q.upper[k] = d + offset;
      q.where[k] = here.side;
      assert(q.lower[k] > q.on_surface);  // in the ball: off the cage
    }
    if (parts.left == end) return;
    if (parts.right == parts.left || parts.right == end) {
      // The points outside the ball are all on one side of the centre: their own box is smaller.
      const Aabb& rest = parts.right == end ? parts.left_box : parts.right_box;
      locate_group(q, parts.left, end, rest, depth + 1, anchor);
    } else if (end - parts.left > kTaskMin) {
      // (`here` outlives the task: this frame waits for it.)
#pragma omp task default(shared)
      locate_group(q, parts.left, parts.right, parts.left_box, depth + 1, anchor);
      locate_group(q, parts.right, end, parts.right_box, depth + 1, anchor);
#pragma omp taskwait
    } else {
      locate_group(q, parts.left, parts.right, parts.left_box, depth + 1, anchor);
      locate_group(q, parts.right, end, parts.right_box, depth + 1, anchor);
    }
    return;
  }
  // Point by point, each anchoring the next.
  Anchor last;
  for (int i = begin; i < end; ++i) {
    const ModelPoint& m = q.points[i];
    const double d = distance_from(q, m.p, anchor);
    const Where side = side_from(q, m.p, d, anchor);
    q.dist[m.index] = d;
    q.where[m.index] = side;
    if (q.locate && d > q.on_surface) {
      last = {m.p, d, side};
      anchor = &last;
    }
  }
}

// Checks 6 and 7 by the model's pieces (faces joined at shared vertices), for a closed cage that
// keeps more than on_surface from every model triangle: a piece then lies in one region of space
// the cage's surface leaves, so one vertex tells the side of all its vertices and surface
// samples. True when every piece, and every vertex of no face, is inside; dist (by point) then
// holds the distances of the vertices located. False when some piece is not inside, or the
// pieces are so many that the point-by-point pass costs less: that pass then says what is where.
bool inside_by_pieces(const Mesh& model, const TriangleBvh& cage_bvh, double on_surface,
                      double near_surface, std::vector<double>& dist) {
  const int nv = static_cast<int>(model.V.size());
  assert(dist.size() >= model.V.size());
  UnionFind pieces(nv);
  std::vector<char> in_face(nv, 0);
  for (const Tri& t : model.F) {
    for (int v : t) in_face[v] = 1;
    pieces.unite(t[0], t[1]);
    pieces.unite(t[0], t[2]);
  }
  std::vector<int> probes;  // a vertex of each piece, and the vertices of no face
  for (int v = 0; v < nv; ++v) {
    if (!in_face[v] || pieces.is_root(v)) probes.push_back(v);
  }
  if (probes.size() > static_cast<size_t>(kMostPieces)) return false;
  const int np = static_cast<int>(probes.size());
  std::vector<char> inside(np);
#pragma omp parallel for schedule(dynamic, 16) if (np > 64)
  for (int i = 0; i < np; ++i) {
    const Vec3& p = model.V[probes[i]];
    const double d = std::sqrt(cage_bvh.closest_point(p).distance_sq);
    dist[probes[i]] = d;
    inside[i] = locate_point(cage_bvh, p, d, on_surface, near_surface) == Where::Inside;
  }
  return std::find(inside.begin(), inside.end(), 0) == inside.end();
}

// Portable uniform double in [0, 1) from a 64-bit Mersenne twister (the standard distributions
// differ between library implementations; this does not).
double uniform01(std::mt19937_64& rng) { return (rng() >> 11) * (1.0 / 9007199254740992.0); }

}  // namespace

InsideTolerances inside_tolerances(double diagonal, double rounding) {
  return {kOnSurface * diagonal, kNearSurface * diagonal, rounding};
}

std::vector<Vec3> sample_surface(const Mesh& mesh, int count, uint32_t seed) {
  const int nf = static_cast<int>(mesh.F.size());
  std::vector<double> cumulative(nf);
#pragma omp parallel for schedule(static) if (nf > 16 * kParallelMin)
  for (int f = 0; f < nf; ++f) {
    prefetch_corners_ahead(mesh, f);
    cumulative[f] = face_area(mesh, f);
  }
  double total = 0;  // summed in order: the same total on any number of threads
  for (int f = 0; f < nf; ++f) cumulative[f] = total += cumulative[f];
  std::vector<Vec3> points;
  if (!(total > 0) || count <= 0) return points;
  points.reserve(count);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < count; ++i) {
    const double pick = uniform01(rng) * total;
    const size_t f = std::min<size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        mesh.F.size() - 1);
    const double r1 = std::sqrt(uniform01(rng)), r2 = uniform01(rng);
    const Tri& t = mesh.F[f];
    points.push_back((1 - r1) * mesh.V[t[0]] + r1 * (1 - r2) * mesh.V[t[1]] +
                     r1 * r2 * mesh.V[t[2]]);
  }
  return points;
}

ModelSides locate_model_points(const Mesh& model, const std::vector<Vec3>& samples,
                               const TriangleBvh& cage_bvh, bool closed, double surface_min,
                               const InsideTolerances& tolerances) {
  const int nm = static_cast<int>(model.V.size() + samples.size());
  ModelSides sides;
  sides.where.assign(nm, Where::Inside);
  sides.dist.assign(nm, kNaN);
  const double on_surface = tolerances.on_surface, near_surface = tolerances.near_surface;
  sides.by_pieces = closed && surface_min > on_surface + tolerances.rounding &&
                    inside_by_pieces(model, cage_bvh, on_surface, near_surface, sides.dist);
  if (sides.by_pieces) return sides;
  std::fill(sides.dist.begin(), sides.dist.end(), kNaN);
  sides.lower.resize(nm);
  sides.upper.resize(nm);
  std::vector<ModelPoint> points = model_points(model, samples);
  const ModelPointQuery query{cage_bvh, closed,     on_surface,  near_surface, tolerances.rounding,
                              points,   sides.dist, sides.lower, sides.upper,  sides.where};
  Aabb box;
  for (const ModelPoint& m : points) box.extend(m.p);
#pragma omp parallel if (nm > kParallelMin)
#pragma omp single
  locate_group(query, 0, nm, box, 0, nullptr);
  return sides;
}

void count_points_outside(const Mesh& model, const std::vector<Vec3>& samples,
                          const ModelSides& sides, CageCheck& out) {
  const int nv = static_cast<int>(model.V.size());
  const int nm = nv + static_cast<int>(samples.size());
  assert(static_cast<int>(sides.where.size()) == nm);
  out.samples = static_cast<int>(samples.size());
  out.vertices_on_boundary = out.vertices_outside = out.samples_outside = 0;
  for (int i = 0; i < nm; ++i) {
    if (sides.where[i] == Where::Inside) continue;
    if (i < nv) {
      ++(sides.where[i] == Where::OnSurface ? out.vertices_on_boundary : out.vertices_outside);
    } else {
      ++out.samples_outside;
    }
  }
}

}  // namespace autocage::cage_check
