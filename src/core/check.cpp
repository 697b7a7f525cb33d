// Cage validation (docs/cage-quality.md). The idea of each check:
// - Topology (closed, 2-manifold, orientation) from one sorted table of directed edge uses: an
//   edge used once is a boundary edge, more than twice non-manifold; two uses in the same direction
//   disagree in orientation. A vertex is a bow-tie when its faces, joined through the edges at the
//   vertex, fall into more than one fan.
// - Self-intersection: candidate face pairs from a BVH over the cage. Pairs with no common vertex
//   must not meet at all. Pairs sharing one vertex v meet beyond v exactly when their corner cones
//   at v share a direction (both triangles are convex and coincide with their cones near v), which
//   is a test on the line where their planes cross. Pairs sharing an edge can only meet beyond it
//   when they are coplanar on the same side (a fold).
// - Contact and the minimum distance: an upper bound from point distances (the smallest the
//   search cage->model below found), then exact triangle-triangle distances for the model triangles
//   within that bound of each cage face (those farther than it from the face's plane or beyond an
//   edge's plane need none). A face the BVH's plane-pruned proximity test finds farther than the
//   bound from all of the model needs no search at all: most of them.
// - Inside, when the cage is closed and keeps more than a rounding distance from every model
//   triangle (the contact test finds the exact distance first): the model's pieces (faces joined
//   at shared vertices) each lie in one region the cage's surface leaves, so one vertex of each,
//   located as below, tells the side of all its vertices and samples. If a piece is outside, or
//   there are thousands of pieces, every point is located as follows.
// - Inside, point by point: ray parity against the cage BVH along two fixed skew directions;
//   when they disagree or the point is very near the cage, the exact winding number (sum of solid
//   angles) decides.
//   The model's points are taken in groups split along their widest axis: the ball about a
//   group's centre with radius the centre's distance to the cage holds no cage point, so the
//   centre's side is the side of every point in it. Only points near the cage go one by one.
//   Two such balls that overlap join their centres without crossing the cage, so a point (or a
//   group's centre) whose ball overlaps that of the last point located takes its side without
//   casting rays; that last point also bounds the closest-point search (d is 1-Lipschitz).
// - Hausdorff cage->model, in one pass: branch and bound over 1:4 subdivisions of the cage's
//   faces. The distance d to the model is 1-Lipschitz and at most the distance to any one model
//   triangle (convex, so largest at a corner of a piece): over a piece with centroid c whose
//   closest model triangle is g, max d <= min(d(c) + R, max over its corners of dist(corner, g)),
//   R the centroid's distance to its farthest corner. The largest d found (at the cage's
//   vertices and the pieces' centroids) is a lower bound L; a piece whose bound exceeds L by more
//   than the tolerance (CheckOptions::hausdorff_tolerance, 1e-4 of the diagonal) is split, the
//   others are done. The value reported is L: at most the tolerance below the true maximum,
//   never above it. Levels are measured one at a time and decided in order, so the pieces do not
//   depend on the threads. The search starts from pieces of equal area, about
//   CheckOptions::cage_samples (4096) of them.
// - Mean distance cage->model: the area-weighted mean of d at the centroids of the final pieces
//   of that search (the midpoint rule). On the 58k-face bunny's 300-face cage it is 1.1 % below
//   its limit (measured with 1M pieces), where the former 44k-point lattice, which weighted its
//   points equally, was 1.9 % above it.
// - Hausdorff model->cage: closest points on the cage's BVH from the model's vertices plus random
//   surface samples, of which only the largest is reported: a point in a ball is within its
//   offset of the centre's distance, and the points that may be the farthest by those bounds are
//   measured exactly. Located by pieces, the points get no balls: the largest distance of an even
//   subsample of them is the floor, and every group of points that may hold a farther one is
//   measured.
// - The convex hull of the model's vertices by qhull, after dropping the vertices strictly inside
//   the hull of a few dozen extreme ones, then those strictly inside the hull of a subsample of
//   the rest (each leaves the hull unchanged). It depends on the model alone and qhull is serial,
//   so it runs on a thread of its own beside the other checks.
// Every parallel loop or task writes per-item results that are then reduced serially (or are
// integer sums), and groups depend on coordinates only, so results do not depend on the number of
// threads.
#include "core/check.h"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>
#include <numeric>
#include <random>

#include "core/bvh.h"
#include "core/convex_hull.h"
#include "core/edge_table.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/union_find.h"

namespace autocage {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Relative tolerances. A face is degenerate when its height is below kFlat times its longest
// edge; two directions are parallel when the sine between them is below kFlat.
constexpr double kFlat = 1e-12;
// Below this sine the planes of two triangles sharing a vertex are treated as one plane.
constexpr double kCoplanarSine = 1e-9;
// Model points closer to the cage than this (relative to the diagonal) are on its boundary.
constexpr double kOnSurface = 1e-10;
// Closer than this (relative) the ray parity is not trusted: the winding number decides.
constexpr double kNearSurface = 1e-6;
// Loops over fewer point queries than this stay on one thread: starting threads costs more.
constexpr int kParallelMin = 4096;
// The distance cage->model: a face is split evenly at most this many times for the mean (4^8
// pieces), and no level of the search splits into more than kMaxPieces pieces (then the search
// stops with what it found, which no real cage comes near: a few hundred are usual).
constexpr int kMaxEvenLevel = 8;
constexpr int kMaxPieces = 1 << 20;

void validate_mesh(const Mesh& mesh, const char* what) {
  const int n = static_cast<int>(mesh.V.size());
  for (size_t i = 0; i < mesh.V.size(); ++i) {
    if (!mesh.V[i].allFinite()) {
      throw InputError("", std::string(what) + ": vertex " + std::to_string(i) + " is not finite");
    }
  }
  for (size_t f = 0; f < mesh.F.size(); ++f) {
    for (int v : mesh.F[f]) {
      if (v < 0 || v >= n) {
        throw InputError("", std::string(what) + ": face " + std::to_string(f) + " uses vertex " +
                                 std::to_string(v) + " of " + std::to_string(n));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Topology

// Vertices whose incident faces, joined when they share an edge at the vertex, form more than one
// connected fan.
int count_bowtie_vertices(const Mesh& mesh) {
  std::vector<std::vector<int>> faces_at = vertex_faces(mesh);
  int bowties = 0;
  std::vector<std::pair<int, int>> spokes;  // (other vertex, local face index)
  UnionFind fans;
  for (int v = 0; v < static_cast<int>(faces_at.size()); ++v) {
    std::vector<int>& faces = faces_at[v];
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    if (faces.size() < 2) continue;
    spokes.clear();
    for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
      for (int w : mesh.F[faces[i]]) {
        if (w != v) spokes.push_back({w, i});
      }
    }
    std::sort(spokes.begin(), spokes.end());
    fans.reset(static_cast<int>(faces.size()));
    for (size_t k = 1; k < spokes.size(); ++k) {
      if (spokes[k].first == spokes[k - 1].first) fans.unite(spokes[k].second, spokes[k - 1].second);
    }
    int roots = 0;
    for (int i = 0; i < fans.size(); ++i) roots += fans.is_root(i);
    assert(roots >= 1);
    if (roots > 1) ++bowties;
  }
  return bowties;
}

// ---------------------------------------------------------------------------------------------
// Self-intersection

bool is_degenerate(const Mesh& mesh, const Tri& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return true;
  const Vec3 &a = mesh.V[t[0]], &b = mesh.V[t[1]], &c = mesh.V[t[2]];
  const double longest_sq =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest_sq == 0 || (b - a).cross(c - a).norm() <= kFlat * longest_sq;
}

// Is direction w in the closed cone {s e1 + t e2 : s, t >= 0}, n = e1 x e2 (w in that plane)?
bool in_cone(const Vec3& w, const Vec3& e1, const Vec3& e2, const Vec3& n) {
  const double scale = w.norm() * n.norm();
  return e1.cross(w).dot(n) >= -kFlat * scale * e1.norm() &&
         w.cross(e2).dot(n) >= -kFlat * scale * e2.norm();
}

// Triangles (v, a, b) and (v, c, d), sharing only v: do they meet anywhere but at v?
bool corners_overlap(const Vec3& v, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 e1 = a - v, e2 = b - v, f1 = c - v, f2 = d - v;
  const Vec3 n1 = e1.cross(e2), n2 = f1.cross(f2);
  Vec3 u = n1.normalized().cross(n2.normalized());
  const double sine = u.norm();
  if (sine > kCoplanarSine) {
    // The triangles can only share directions along the line where their planes cross.
    u /= sine;
    return (in_cone(u, e1, e2, n1) && in_cone(u, f1, f2, n2)) ||
           (in_cone(-u, e1, e2, n1) && in_cone(-u, f1, f2, n2));
  }
  // One plane: two convex cones (< 180 degrees) overlap iff a side of one lies in the other.
  return in_cone(f1, e1, e2, n1) || in_cone(f2, e1, e2, n1) || in_cone(e1, f1, f2, n2) ||
         in_cone(e2, f1, f2, n2);
}

// Triangles (p, q, c) and (p, q, d) sharing edge pq: they meet beyond it only when folded flat
// onto each other (coplanar, c and d on the same side of pq).
bool edge_fold(const Vec3& p, const Vec3& q, const Vec3& c, const Vec3& d) {
  const Vec3 e = (q - p).normalized();
  const Vec3 uc = (c - p) - e * e.dot(c - p), ud = (d - p) - e * e.dot(d - p);
  return uc.cross(ud).norm() <= kFlat * uc.norm() * ud.norm() && uc.dot(ud) > 0;
}

// Do cage faces f and g (both non-degenerate) meet beyond the vertices they share?
bool faces_intersect(const Mesh& mesh, int f, int g) {
  const Tri &s = mesh.F[f], &t = mesh.F[g];
  int shared = 0, si[3], ti[3];  // positions of the shared vertices in s and t
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (s[i] == t[j]) {
        si[shared] = i;
        ti[shared] = j;
        ++shared;
      }
    }
  }
  const auto& V = mesh.V;
  if (shared == 0) return triangles_intersect(V[s[0]], V[s[1]], V[s[2]], V[t[0]], V[t[1]], V[t[2]]);
  if (shared == 1) {
    const int i = si[0], j = ti[0];
    return corners_overlap(V[s[i]], V[s[(i + 1) % 3]], V[s[(i + 2) % 3]], V[t[(j + 1) % 3]],
                           V[t[(j + 2) % 3]]);
  }
  if (shared == 2) {
    const int c = 3 - si[0] - si[1], d = 3 - ti[0] - ti[1];
    return edge_fold(V[s[si[0]]], V[s[si[1]]], V[s[c]], V[t[d]]);
  }
  return true;  // the same three vertices: the faces coincide
}

Aabb face_box(const Mesh& mesh, const Tri& t) {
  Aabb box;
  for (int v : t) box.extend(mesh.V[v]);
  return box;
}

// ---------------------------------------------------------------------------------------------
// Inside tests

// Two skew unit directions: no axis, face diagonal or simple ratio.
const Vec3 kRayDirs[2] = {Vec3(0.2798, 0.4516, 0.8472).normalized(),
                          Vec3(-0.7313, 0.3951, -0.5559).normalized()};

enum class Where { Inside, OnSurface, Outside };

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
struct ModelPoint {
  Vec3 p;
  int index;  // into the caller's arrays
};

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

// Groups of this many points or fewer are tested point by point.
constexpr int kGroupMin = 8;
// Groups larger than this are split in parallel tasks.
constexpr int kTaskMin = 8192;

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

// Model point i: the model's vertices, then the surface samples.
ModelPoint model_point(const Mesh& model, const std::vector<Vec3>& samples, int i) {
  const int nv = static_cast<int>(model.V.size());
  return {i < nv ? model.V[i] : samples[i - nv], i};
}

std::vector<ModelPoint> model_points(const Mesh& model, const std::vector<Vec3>& samples) {
  std::vector<ModelPoint> points(model.V.size() + samples.size());
  for (size_t i = 0; i < points.size(); ++i)
    points[i] = model_point(model, samples, static_cast<int>(i));
  return points;
}

// Checks 6 and 7 by the model's pieces (faces joined at shared vertices), for a closed cage that
// keeps more than on_surface from every model triangle: a piece then lies in one region of space
// the cage's surface leaves, so one vertex tells the side of all its vertices and surface
// samples. True when every piece, and every vertex of no face, is inside; then, if `measure`,
// dist (by point: model vertices, then samples) holds the exact distances to the cage of the
// points that may be the farthest, and NaN for points no farther than those. False when some
// piece is not inside, or the pieces are so many that the point-by-point pass costs less: that
// pass then says what is where.
constexpr int kMostPieces = 4096;
bool inside_by_pieces(const Mesh& model, const std::vector<Vec3>& samples,
                      const TriangleBvh& cage_bvh, double on_surface, double near_surface,
                      double rounding, bool measure, std::vector<double>& dist) {
  const int nv = static_cast<int>(model.V.size());
  const int nm = nv + static_cast<int>(samples.size());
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
  if (std::find(inside.begin(), inside.end(), 0) != inside.end()) return false;
  if (!measure) return true;
  // The farthest: a floor from an even subsample of the points, then exactly every point that
  // may be farther (measure_farthest).
  std::vector<ModelPoint> points = model_points(model, samples);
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
  return true;
}

// Portable uniform double in [0, 1) from a 64-bit Mersenne twister (the standard distributions
// differ between library implementations; this does not).
double uniform01(std::mt19937_64& rng) { return (rng() >> 11) * (1.0 / 9007199254740992.0); }

std::vector<Vec3> sample_surface(const Mesh& mesh, int count, uint32_t seed) {
  const int nf = static_cast<int>(mesh.F.size());
  std::vector<double> cumulative(nf);
#pragma omp parallel for schedule(static) if (nf > 16 * kParallelMin)
  for (int f = 0; f < nf; ++f) cumulative[f] = face_area(mesh, f);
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

// ---------------------------------------------------------------------------------------------
// Measures

// Distances from the cage to the model by branch and bound over 1:4 subdivisions of the cage's
// faces. The distance to the model, d, is 1-Lipschitz, and at most the distance to any one model
// triangle, a convex function whose largest value over a triangle is at a corner. So over a
// piece with centroid c, whose closest model triangle is g, max d <= min(d(c) + R, max over the
// corners of dist(corner, g)), R the largest corner distance from c. The second bound grows only
// quadratically with the piece where the closest points lie square to it (around an interior
// maximum) and is 0 on a piece lying on the model.
struct CageDistances {
  double farthest = -kInf;  // largest distance found: within the tolerance below the true one
  double mean = kNaN;       // area-weighted, over the final pieces' centroids
  double nearest = kInf;    // smallest distance found (an upper bound on the surfaces' distance)
};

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

// The distance from each of the cage's vertices to the model.
std::vector<double> vertex_distances(const Mesh& cage, const TriangleBvh& model_bvh) {
  const int n = static_cast<int>(cage.V.size());
  std::vector<double> dist(n, kInf);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int v = 0; v < n; ++v) dist[v] = std::sqrt(model_bvh.closest_point(cage.V[v]).distance_sq);
  return dist;
}

// tolerance: absolute. target: about this many pieces in all for the mean (faces are split
// evenly to that density first, whatever their distance). rounding: absolute.
CageDistances measure_cage_to_model(const Mesh& cage, const TriangleBvh& model_bvh, int target,
                                    double tolerance, double rounding) {
  CageDistances out;
  const Mesh& model = model_bvh.mesh();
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
      const Tri& g = model.F[near.face];
      const Vec3 &p = model.V[g[0]], &q = model.V[g[1]], &r = model.V[g[2]];
      double corner_sq = 0, radius_sq = 0;
      for (const Vec3& x : piece.corner) {
        corner_sq = std::max(corner_sq, point_triangle_distance_sq(x, p, q, r));
        radius_sq = std::max(radius_sq, (x - centre).squaredNorm());
      }
      bound[i] = std::min(std::sqrt(corner_sq), dist[i] + std::sqrt(radius_sq)) + rounding;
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

// The points that may be vertices of their convex hull: those not strictly inside (by more than
// `margin`) the hull of their extreme points along a few dozen directions. Dropping points inside
// the hull leaves the hull as it was, and qhull has far fewer points to sort out. The cells of a
// grid wholly inside drop their points at once; only points in the other cells are tested. All
// points if the extremes are flat.
std::vector<Vec3> hull_candidates(const std::vector<Vec3>& points, double margin) {
  if (static_cast<int>(points.size()) < kParallelMin) return points;  // qhull is quick enough
  // Directions spread evenly over a half sphere (a Fibonacci spiral), each searched both ways.
  constexpr int kDirs = 48;
  std::vector<Vec3> dirs;
  for (int k = 0; k < kDirs; ++k) {
    const double z = (k + 0.5) / kDirs, r = std::sqrt(1 - z * z), phi = k * 2.399963229728653;
    dirs.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  const int np = static_cast<int>(points.size());
  std::array<int, 2 * kDirs> extreme{};
  std::array<double, 2 * kDirs> value;
  value.fill(-kInf);
  // Any points make an inner hull: every fourth is as good and a quarter of the work.
  for (int i = 0; i < np; i += 4) {
    for (int k = 0; k < kDirs; ++k) {
      const double v = dirs[k].dot(points[i]);
      if (v > value[2 * k]) value[2 * k] = v, extreme[2 * k] = i;
      if (-v > value[2 * k + 1]) value[2 * k + 1] = -v, extreme[2 * k + 1] = i;
    }
  }
  std::vector<Vec3> corners;
  for (int i : extreme) corners.push_back(points[i]);
  Mesh inner;
  try {
    inner = convex_hull(corners);
  } catch (const Error&) {
    return points;
  }
  std::vector<Vec3> normals;
  std::vector<double> offsets;
  for (const Tri& t : inner.F) {
    const Vec3 &a = inner.V[t[0]], &b = inner.V[t[1]], &c = inner.V[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double longest_sq =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    // A sliver's plane is not to be trusted; without it the test would drop points outside.
    if (!(n.norm() > 1e-6 * longest_sq)) return points;
    normals.push_back(n.normalized());
    offsets.push_back(normals.back().dot(a) - margin);
  }
  const int nf = static_cast<int>(normals.size());
  auto strictly_inside = [&](const Vec3& p) {
    for (int f = 0; f < nf; ++f) {
      if (!(normals[f].dot(p) < offsets[f])) return false;
    }
    return true;
  };
  // A cell is inside when its corner farthest along each normal is.
  // About four points a cell if they filled the box; a surface fills far fewer cells.
  const int cells = std::clamp(static_cast<int>(std::cbrt(np / 4.0)), 16, 64);
  const Aabb box = bounding_box(points);
  const Vec3 size = box.extent() / cells;
  auto cell_of = [&](const Vec3& p, int axis) {
    return size[axis] > 0
               ? std::clamp(static_cast<int>((p[axis] - box.min[axis]) / size[axis]), 0, cells - 1)
               : 0;
  };
  std::vector<int> cell(np);
  std::vector<char> cell_inside(cells * cells * cells, 0);  // 1 if used, then 2 if inside
  for (int i = 0; i < np; ++i) {
    const Vec3& p = points[i];
    cell[i] = cell_of(p, 0) + cells * (cell_of(p, 1) + cells * cell_of(p, 2));
    cell_inside[cell[i]] = 1;
  }
#pragma omp parallel for schedule(dynamic, 64) if (np > 16 * kParallelMin)
  for (int c = 0; c < cells * cells * cells; ++c) {
    if (!cell_inside[c]) continue;
    const Vec3 lo =
        box.min + size.cwiseProduct(Vec3(c % cells, c / cells % cells, c / cells / cells));
    bool inside = true;
    for (int f = 0; f < nf && inside; ++f) {
      const Vec3& n = normals[f];
      const Vec3 far(n.x() > 0 ? size.x() : 0, n.y() > 0 ? size.y() : 0, n.z() > 0 ? size.z() : 0);
      inside = n.dot(lo + far) < offsets[f] - margin;  // the margin covers the cell's rounding
    }
    if (inside) cell_inside[c] = 2;
  }
  std::vector<char> keep(np);
#pragma omp parallel for schedule(static) if (np > 16 * kParallelMin)
  for (int i = 0; i < np; ++i) keep[i] = cell_inside[cell[i]] != 2 && !strictly_inside(points[i]);
  std::vector<Vec3> out = inner.V;  // the hull's own vertices are not kept by the test
  for (int i = 0; i < np; ++i) {
    if (keep[i]) out.push_back(points[i]);
  }
  return out;
}

// hull_candidates' idea once more, much finer: the points not strictly inside (by more than
// `margin`) the hull of an even subsample of them, plus that hull's vertices. A point is inside a
// convex hull about an interior point o exactly when it is below the plane of the facet whose cone
// from o holds it. That facet is found by walking across facets from the last one found (points
// come in mesh order, near each other), and a point is dropped only when it is below that facet's
// and its three neighbours' planes by the margin: a walk that rounding ends beside the right facet
// keeps the point rather than drop it. Fixed chunks of points start from facet 0, so the result
// does not depend on the threads.
std::vector<Vec3> drop_inside_sample_hull(const std::vector<Vec3>& points, double margin) {
  constexpr int kSample = 4096;
  const int np = static_cast<int>(points.size());
  if (np < 4 * kSample) return points;
  std::vector<Vec3> sample;
  for (int i = 0; i < np; i += np / kSample) sample.push_back(points[i]);
  Mesh hull;
  try {
    hull = convex_hull(sample);
  } catch (const Error&) {
    return points;
  }
  const int nf = static_cast<int>(hull.F.size()), nv = static_cast<int>(hull.V.size());
  Vec3 o = Vec3::Zero();
  for (const Vec3& v : hull.V) o += v;
  o /= nv;
  std::vector<Vec3> normal(nf);
  std::vector<double> offset(nf);
  std::vector<std::array<Vec3, 3>> side(nf);  // side[f][k] . w >= 0: w beside edge k, inward
  std::vector<std::array<int, 3>> across(nf, {-1, -1, -1});  // the face beyond side k
  for (int f = 0; f < nf; ++f) {
    const Tri& t = hull.F[f];
    const Vec3 &a = hull.V[t[0]], &b = hull.V[t[1]], &c = hull.V[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double longest_sq =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!(n.norm() > 1e-6 * longest_sq)) return points;  // as in hull_candidates: no slivers
    normal[f] = n.normalized();
    offset[f] = normal[f].dot(a) - margin;
    for (int k = 0; k < 3; ++k) {
      side[f][k] = (hull.V[t[k]] - o).cross(hull.V[t[(k + 1) % 3]] - o);
    }
  }
  const EdgeTable edges = edge_table(hull);
  for (int e = 0; e < edges.size(); ++e) {
    if (edges.uses(e) != 2) return points;  // not closed: keep all
    const int u = edges.use[edges.first[e]], w = edges.use[edges.first[e] + 1];
    if (EdgeTable::forward(u) == EdgeTable::forward(w)) return points;  // nor if not oriented
    across[EdgeTable::face(u)][EdgeTable::side(u) % 3] = EdgeTable::face(w);
    across[EdgeTable::face(w)][EdgeTable::side(w) % 3] = EdgeTable::face(u);
  }
  auto below = [&](int f, const Vec3& p) { return normal[f].dot(p) < offset[f]; };
  std::vector<char> keep(np, 1);
  constexpr int kChunk = 4096;
  const int chunks = (np + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(dynamic, 1)
  for (int chunk = 0; chunk < chunks; ++chunk) {
    int f = 0;
    for (int i = chunk * kChunk; i < std::min(np, (chunk + 1) * kChunk); ++i) {
      const Vec3& p = points[i];
      const Vec3 w = p - o;
      bool found = false;
      for (int step = 0; step < nf && !found; ++step) {
        int worst = -1;
        double worst_value = 0;
        for (int k = 0; k < 3; ++k) {
          const double g = side[f][k].dot(w);
          if (g < worst_value) worst_value = g, worst = k;
        }
        if (worst < 0) {
          found = true;
        } else {
          f = across[f][worst];
        }
      }
      if (!found) continue;  // kept
      keep[i] = !(below(f, p) && below(across[f][0], p) && below(across[f][1], p) &&
                  below(across[f][2], p));
    }
  }
  std::vector<Vec3> out = hull.V;
  for (int i = 0; i < np; ++i) {
    if (keep[i]) out.push_back(points[i]);
  }
  return out;
}

void measure_triangle_shapes(const Mesh& mesh, CageCheck& out) {
  double min_angle = kInf, max_aspect = 0;
  for (const Tri& t : mesh.F) {
    const Vec3 p[3] = {mesh.V[t[0]], mesh.V[t[1]], mesh.V[t[2]]};
    double perimeter = 0, longest = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      min_angle = std::min(min_angle, std::atan2(u.cross(w).norm(), u.dot(w)));
      const double len = u.norm();
      perimeter += len;
      longest = std::max(longest, len);
    }
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    // longest / (2 sqrt(3) inradius), inradius = 2 area / perimeter.
    max_aspect =
        std::max(max_aspect, area > 0 ? longest * perimeter / (4 * std::sqrt(3.0) * area) : kInf);
  }
  out.min_angle_deg = mesh.F.empty() ? kNaN : min_angle * 180.0 / M_PI;
  out.max_aspect_ratio = mesh.F.empty() ? kNaN : max_aspect;
}

std::string plural(long n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string format_number(double x, const char* fmt = "%.4g") {
  if (std::isnan(x)) return "n/a";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

// What a failed check means, to begin the one-line reason.
const char* failure_phrase(CheckKind kind) {
  switch (kind) {
    case CheckKind::Closed:
      return "not closed";
    case CheckKind::Manifold:
      return "not 2-manifold";
    case CheckKind::Oriented:
      return "not outward oriented";
    case CheckKind::NoSelfIntersection:
      return "self-intersecting";
    case CheckKind::NoContact:
      return "touches the model";
    case CheckKind::VerticesInside:
      return "model vertices not inside";
    case CheckKind::SamplesInside:
      return "model surface not inside";
  }
  return "";
}

const char* check_title(CheckKind kind) {
  switch (kind) {
    case CheckKind::Closed:
      return "closed";
    case CheckKind::Manifold:
      return "2-manifold";
    case CheckKind::Oriented:
      return "outward oriented";
    case CheckKind::NoSelfIntersection:
      return "no self-intersection";
    case CheckKind::NoContact:
      return "no contact with the model";
    case CheckKind::VerticesInside:
      return "model vertices inside";
    case CheckKind::SamplesInside:
      return "model surface inside";
  }
  return "";
}

}  // namespace

const char* check_name(CheckKind kind) {
  switch (kind) {
    case CheckKind::Closed:
      return "closed";
    case CheckKind::Manifold:
      return "manifold";
    case CheckKind::Oriented:
      return "oriented";
    case CheckKind::NoSelfIntersection:
      return "no_self_intersection";
    case CheckKind::NoContact:
      return "no_contact";
    case CheckKind::VerticesInside:
      return "vertices_inside";
    case CheckKind::SamplesInside:
      return "samples_inside";
  }
  return "";
}

const char* check_status_name(CheckStatus status) {
  switch (status) {
    case CheckStatus::Passed:
      return "passed";
    case CheckStatus::Failed:
      return "failed";
    case CheckStatus::Skipped:
      return "skipped";
  }
  return "";
}

bool CageCheck::valid() const {
  return std::all_of(status.begin(), status.end(),
                     [](CheckStatus s) { return s == CheckStatus::Passed; });
}

namespace {

// given_bvh: over the model, or null to build one.
CageCheck run_checks(const Mesh& model, const TriangleBvh* given_bvh, const Mesh& cage,
                     const CheckOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (model.V.empty()) throw InputError("", "the model has no vertices");
  if (cage.F.empty()) throw InputError("", "the cage has no faces");
  validate_mesh(model, "model");
  validate_mesh(cage, "cage");

  CageCheck out;
  auto lap_start = start;
  auto lap = [&](const char* phase) {  // closes the phase that began at the previous lap
    const auto now = std::chrono::steady_clock::now();
    out.phase_seconds.push_back({phase, std::chrono::duration<double>(now - lap_start).count()});
    lap_start = now;
  };
  out.threads = omp_get_max_threads();
  out.faces = static_cast<int>(cage.F.size());
  out.vertices = static_cast<int>(cage.V.size());
  out.face_ratio = model.F.empty() ? kNaN : double(cage.F.size()) / double(model.F.size());
  const Aabb model_box = bounding_box(model.V);
  out.diagonal = model_box.diagonal();
  const double diagonal = out.diagonal > 0 ? out.diagonal : 1.0;  // a single-point model
  auto set = [&](CheckKind kind, bool ok, std::string detail) {
    out.status[static_cast<int>(kind)] = ok ? CheckStatus::Passed : CheckStatus::Failed;
    out.detail[static_cast<int>(kind)] = ok ? "" : std::move(detail);
  };

  // 1-3: topology and orientation.
  const EdgeCounts edges = count_edges(cage);
  out.boundary_edges = edges.boundary;
  out.nonmanifold_edges = edges.nonmanifold;
  out.nonmanifold_vertices = count_bowtie_vertices(cage);
  out.misoriented_edges = edges.misoriented;
  out.cage_volume = signed_volume(cage);
  const bool cage_closed = edges.closed();
  set(CheckKind::Closed, edges.boundary == 0,
      plural(edges.boundary, "boundary edge", "boundary edges"));
  {
    std::string detail;
    if (edges.nonmanifold)
      detail = plural(edges.nonmanifold, "edge", "edges") + " in more than two faces";
    if (out.nonmanifold_vertices) {
      if (!detail.empty()) detail += ", ";
      detail += plural(out.nonmanifold_vertices, "bow-tie vertex", "bow-tie vertices");
    }
    set(CheckKind::Manifold, detail.empty(), detail);
  }
  if (edges.misoriented) {
    set(CheckKind::Oriented, false,
        plural(edges.misoriented, "edge whose faces run", "edges whose faces run") +
            " the same way along it");
  } else {
    // The sign of the volume only means something for a closed surface.
    set(CheckKind::Oriented, !cage_closed || out.cage_volume > 0,
        "signed volume " + format_number(out.cage_volume) + " (faces point inward)");
  }

  lap("topology");
  // The hull of the model's vertices depends on the model alone, and qhull runs on one thread:
  // unless the caller made it already, it runs beside the checks below, which leave a core idle
  // now and then.
  std::shared_future<double> hull_volume = options.model_hull_volume;
  if (cage_closed && !hull_volume.valid()) {
    hull_volume = std::async(std::launch::async, [&model] { return model_hull_volume(model); });
  }

  // 4: degenerate faces and intersecting pairs.
  const TriangleBvh cage_bvh(cage);
  const int nf = static_cast<int>(cage.F.size());
  std::vector<char> degenerate(nf);
  for (int f = 0; f < nf; ++f) degenerate[f] = is_degenerate(cage, cage.F[f]);
  out.degenerate_faces = static_cast<int>(std::count(degenerate.begin(), degenerate.end(), 1));
  {
    std::vector<int> pairs(nf, 0);
#pragma omp parallel for schedule(dynamic, 16) if (nf > kParallelMin / 16)
    for (int f = 0; f < nf; ++f) {
      if (degenerate[f]) continue;
      cage_bvh.for_each_near(face_box(cage, cage.F[f]), 0, [&](int g) {
        if (g > f && !degenerate[g] && faces_intersect(cage, f, g)) ++pairs[f];
        return true;
      });
    }
    out.intersecting_pairs = std::accumulate(pairs.begin(), pairs.end(), 0);
    std::string detail;
    if (out.intersecting_pairs) {
      detail = plural(out.intersecting_pairs, "intersecting face pair", "intersecting face pairs");
    }
    if (out.degenerate_faces) {
      if (!detail.empty()) detail += ", ";
      detail += plural(out.degenerate_faces, "degenerate face", "degenerate faces");
    }
    set(CheckKind::NoSelfIntersection, detail.empty(), detail);
  }

  lap("self_intersection");

  // Distances from the cage to the model (Hausdorff, mean), which also bound the minimum distance.
  std::unique_ptr<TriangleBvh> own_bvh;
  if (!given_bvh) own_bvh = std::make_unique<TriangleBvh>(model);
  const TriangleBvh& model_bvh = given_bvh ? *given_bvh : *own_bvh;
  lap("model_bvh");
  // Far above the rounding error of a distance, a box centre or a radius, far below anything
  // measured.
  Aabb both = model_box;
  both.extend(cage_bvh.bounds());
  const double rounding =
      1e-9 * (diagonal + both.min.cwiseAbs().cwiseMax(both.max.cwiseAbs()).maxCoeff());
  CageDistances cage_dist;
  if (!model.F.empty()) {
    if (options.distances) {
      cage_dist = measure_cage_to_model(cage, model_bvh, options.cage_samples,
                                        options.hausdorff_tolerance * diagonal, rounding);
    } else {
      // The least distance of a vertex bounds the distance between the surfaces from above,
      // which is all the contact test needs.
      for (double d : vertex_distances(cage, model_bvh)) {
        cage_dist.nearest = std::min(cage_dist.nearest, d);
      }
    }
  }

  lap("cage_to_model");
  // 5: contact, with the exact minimum distance. The cage's distances give an upper bound d0 on
  // the distance between the surfaces; a closer pair of triangles must lie within d0 of each
  // other.
  const double clearance = options.clearance * diagonal;
  const double bound = cage_dist.nearest;
  std::vector<double> face_min(nf, kInf);
  if (!model.F.empty()) {
    const double radius = std::max(bound, clearance), slack = 1e-9 * diagonal;
#pragma omp parallel for schedule(dynamic, 4) if (nf > kParallelMin / 64)
    for (int f = 0; f < nf; ++f) {
      const Tri& t = cage.F[f];
      const Vec3 &a = cage.V[t[0]], &b = cage.V[t[1]], &c = cage.V[t[2]];
      // Most faces are farther than the radius from all of the model (one of them is at the best
      // distance found): the BVH's own test says so with plane bounds on whole nodes, far sooner
      // than the search below, which would visit every model triangle in the face's grown box.
      if (!model_bvh.triangle_within(a, b, c, radius + slack)) continue;
      // Model triangles entirely farther than the best distance from the face's plane, on one
      // side, cannot be closer: most candidates of a tight cage go that way, before any exact test.
      // Nor can those entirely beyond one of the planes through an edge, square to the face, by
      // more than that: the ones where the face's plane cuts the model beside the face.
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() > 0) n.normalize();  // a degenerate face prunes nothing
      const Vec3* corner[3] = {&a, &b, &c};
      Vec3 side[3];  // outward in the face's plane, square to each edge
      for (int k = 0; k < 3; ++k) {
        side[k] = (*corner[(k + 1) % 3] - *corner[k]).cross(n);
        if (side[k].norm() > 0) side[k].normalize();
      }
      double best_sq = radius * radius, best = radius;
      bool found = false;
      model_bvh.for_each_near(face_box(cage, t), radius, [&](int g) {
        const Tri& s = model.F[g];
        const Vec3 &p0 = model.V[s[0]], &p1 = model.V[s[1]], &p2 = model.V[s[2]];
        const double h0 = n.dot(p0 - a), h1 = n.dot(p1 - a), h2 = n.dot(p2 - a);
        // (With slack: rounding must not prune a triangle the exact test calls touching.)
        const double reach = best + slack;
        if (std::min({h0, h1, h2}) > reach || std::max({h0, h1, h2}) < -reach) return true;
        for (int k = 0; k < 3; ++k) {
          const Vec3& m = side[k];
          const Vec3& o = *corner[k];
          if (m.dot(p0 - o) > reach && m.dot(p1 - o) > reach && m.dot(p2 - o) > reach) return true;
        }
        const double d_sq = triangle_triangle_distance_sq(a, b, c, p0, p1, p2);
        if (d_sq <= best_sq) {
          found = true;
          best_sq = d_sq;
          best = std::sqrt(d_sq);
        }
        return !(found && best_sq == 0);  // nothing is closer than touching
      });
      if (found) face_min[f] = best;
    }
  }
  for (int f = 0; f < nf; ++f) out.contact_faces += face_min[f] <= clearance;
  // The distance between the surfaces (infinite: no model face, or none within the bound).
  const double surface_min =
      face_min.empty() ? kInf : *std::min_element(face_min.begin(), face_min.end());
  set(CheckKind::NoContact, out.contact_faces == 0,
      clearance > 0
          ? plural(out.contact_faces, "cage face", "cage faces") + " within " +
                format_number(options.clearance) + " of the diagonal of the model"
          : plural(out.contact_faces, "cage face meets", "cage faces meet") + " the model");
  lap("contact");

  // 6, 7 and the distances from the model to the cage.
  const std::vector<Vec3> samples = sample_surface(model, options.surface_samples, options.seed);
  const int nv = static_cast<int>(model.V.size());
  const int nm = nv + static_cast<int>(samples.size());
  std::vector<double> model_dist(nm, kNaN), lower(nm), upper(nm);
  std::vector<Where> where(nm, Where::Inside);
  const double on_surface = kOnSurface * diagonal, near_surface = kNearSurface * diagonal;
  double farthest = -kInf, nearest = kInf;
  const bool by_pieces = cage_closed && surface_min > on_surface + rounding &&
                         inside_by_pieces(model, samples, cage_bvh, on_surface, near_surface,
                                          rounding, options.distances, model_dist);
  if (!by_pieces) {
    std::fill(model_dist.begin(), model_dist.end(), kNaN);
    std::vector<ModelPoint> points = model_points(model, samples);
    const ModelPointQuery query{cage_bvh, cage_closed, on_surface, near_surface, rounding,
                                points,   model_dist,  lower,      upper,        where};
    Aabb box;
    for (const ModelPoint& m : points) box.extend(m.p);
#pragma omp parallel if (nm > kParallelMin)
#pragma omp single
    locate_group(query, 0, nm, box, 0, nullptr);
    // Exact distances where a ball's bounds leave the largest open, for the farthest (only the
    // distances need them). The largest lower bound is at most the largest distance, so a point
    // whose upper bound is below it (with room for rounding) cannot be the farthest, and every
    // point that can be is measured. (The smallest needs no such care: the exact minimum is the
    // contact test's.)
    double threshold = -kInf;
    for (int i = 0; i < nm; ++i) {
      if (std::isnan(model_dist[i])) {
        threshold = std::max(threshold, lower[i]);
      } else {
        threshold = std::max(threshold, model_dist[i]);
        nearest = std::min(nearest, model_dist[i]);
      }
    }
    if (options.distances) {
      std::vector<ModelPoint> open;
      for (int i = 0; i < nm; ++i) {
        if (std::isnan(model_dist[i]) && upper[i] + rounding > threshold) {
          open.push_back(model_point(model, samples, i));
        }
      }
      const int n = static_cast<int>(open.size());
#pragma omp parallel if (n > kParallelMin)
#pragma omp single
      measure_farthest(cage_bvh, open, 0, n, threshold, rounding, model_dist, 0);
    }
  }
  for (double d : model_dist) {
    if (std::isnan(d)) continue;
    farthest = std::max(farthest, d);
    nearest = std::min(nearest, d);
  }
  lap("model_to_cage_and_inside");
  out.samples = static_cast<int>(samples.size());
  for (int i = 0; i < nm; ++i) {
    if (where[i] == Where::Inside) continue;
    if (i < nv) {
      ++(where[i] == Where::OnSurface ? out.vertices_on_boundary : out.vertices_outside);
    } else {
      ++out.samples_outside;
    }
  }
  if (!cage_closed) {
    const char* why = "inside is undefined: some cage edge is in an odd number of faces";
    out.status[static_cast<int>(CheckKind::VerticesInside)] = CheckStatus::Skipped;
    out.status[static_cast<int>(CheckKind::SamplesInside)] = CheckStatus::Skipped;
    out.detail[static_cast<int>(CheckKind::VerticesInside)] = why;
    out.detail[static_cast<int>(CheckKind::SamplesInside)] = why;
  } else {
    std::string detail = std::to_string(out.vertices_outside + out.vertices_on_boundary) + " of " +
                         std::to_string(nv) +
                         " model vertices: " + std::to_string(out.vertices_outside) + " outside, " +
                         std::to_string(out.vertices_on_boundary) + " on the cage";
    set(CheckKind::VerticesInside, out.vertices_outside + out.vertices_on_boundary == 0, detail);
    set(CheckKind::SamplesInside, out.samples_outside == 0,
        std::to_string(out.samples_outside) + " of " + std::to_string(out.samples) +
            " surface samples outside or on the cage");
  }

  out.min_distance = std::min({cage_dist.nearest, nearest, surface_min});
  if (std::isinf(out.min_distance)) out.min_distance = kNaN;
  // Measures.
  if (options.distances) {
    if (!model.F.empty()) {
      out.hausdorff_cage_to_model = cage_dist.farthest / diagonal;
      out.mean_distance_cage_to_model = cage_dist.mean / diagonal;
    }
    out.hausdorff_model_to_cage = farthest / diagonal;
  }
  measure_triangle_shapes(cage, out);

  const EdgeCounts model_edges = count_edges(model);
  out.model_closed = !model.F.empty() && model_edges.closed();
  if (cage_closed) {
    const double model_volume = std::abs(signed_volume(model));
    if (out.model_closed && model_volume > 0) out.volume_ratio = out.cage_volume / model_volume;
    const double volume = hull_volume.get();
    if (volume > 0) out.hull_volume_ratio = out.cage_volume / volume;
  }

  lap("measures");
  for (int k = 0; k < kCheckCount; ++k) {
    if (out.status[k] == CheckStatus::Failed) {
      out.reason = std::string(failure_phrase(static_cast<CheckKind>(k))) + ": " + out.detail[k];
      break;
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

double model_hull_volume(const Mesh& model) {
  const Aabb box = bounding_box(model.V);
  try {
    // Above the rounding of a plane test (which grows with the coordinates): a point is dropped
    // only when certainly inside.
    const double margin = 1e-9 * ((box.diagonal() > 0 ? box.diagonal() : 1.0) +
                                  box.min.cwiseAbs().cwiseMax(box.max.cwiseAbs()).maxCoeff());
    return signed_volume(
        convex_hull(drop_inside_sample_hull(hull_candidates(model.V, margin), margin)));
  } catch (const Error&) {
    return kNaN;  // a flat model has no hull volume: the ratio stays NaN
  }
}

CageCheck check_cage(const Mesh& model, const Mesh& cage, const CheckOptions& options) {
  return run_checks(model, nullptr, cage, options);
}

CageCheck check_cage(const Mesh& model, const TriangleBvh& model_bvh, const Mesh& cage,
                     const CheckOptions& options) {
  if (&model_bvh.mesh() != &model) throw Error("check_cage: the BVH is not over the model");
  return run_checks(model, &model_bvh, cage, options);
}

nlohmann::json check_to_json(const CageCheck& c) {
  using nlohmann::json;
  // NaN and infinity have no JSON form: they become null.
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json time = {{"seconds", c.seconds}, {"threads", c.threads}};
  for (const auto& [phase, seconds] : c.phase_seconds) time["phases"][phase] = seconds;
  json checks = json::array();
  for (int k = 0; k < kCheckCount; ++k) {
    checks.push_back({{"name", check_name(static_cast<CheckKind>(k))},
                      {"status", check_status_name(c.status[k])},
                      {"detail", c.detail[k]}});
  }
  return {
      {"valid", c.valid()},
      {"reason", c.valid() ? json(nullptr) : json(c.reason)},
      {"checks", checks},
      {"counts",
       {{"boundary_edges", c.boundary_edges},
        {"nonmanifold_edges", c.nonmanifold_edges},
        {"nonmanifold_vertices", c.nonmanifold_vertices},
        {"misoriented_edges", c.misoriented_edges},
        {"intersecting_pairs", c.intersecting_pairs},
        {"degenerate_faces", c.degenerate_faces},
        {"contact_faces", c.contact_faces},
        {"vertices_outside", c.vertices_outside},
        {"vertices_on_boundary", c.vertices_on_boundary},
        {"samples", c.samples},
        {"samples_outside", c.samples_outside}}},
      {"measures",
       {{"faces", c.faces},
        {"vertices", c.vertices},
        {"face_ratio", num(c.face_ratio)},
        {"cage_volume", num(c.cage_volume)},
        {"model_closed", c.model_closed},
        {"volume_ratio", num(c.volume_ratio)},
        {"hull_volume_ratio", num(c.hull_volume_ratio)},
        {"hausdorff_cage_to_model", num(c.hausdorff_cage_to_model)},
        {"hausdorff_model_to_cage", num(c.hausdorff_model_to_cage)},
        {"mean_distance_cage_to_model", num(c.mean_distance_cage_to_model)},
        {"min_angle_deg", num(c.min_angle_deg)},
        {"max_aspect_ratio", num(c.max_aspect_ratio)},
        {"min_distance", num(c.min_distance)},
        {"min_distance_relative", num(c.diagonal > 0 ? c.min_distance / c.diagonal : kNaN)},
        {"diagonal", num(c.diagonal)}}},
      {"time", time},
  };
}

std::string check_to_text(const CageCheck& c) {
  std::string s = "checks:\n";
  char line[256];
  for (int k = 0; k < kCheckCount; ++k) {
    const CheckKind kind = static_cast<CheckKind>(k);
    const char* mark = c.status[k] == CheckStatus::Passed   ? "ok"
                       : c.status[k] == CheckStatus::Failed ? "FAILED"
                                                            : "skipped";
    std::snprintf(line, sizeof line, "  %d. %-27s %s", k + 1, check_title(kind), mark);
    s += line;
    if (!c.detail[k].empty()) s += ": " + c.detail[k];
    s += "\n";
  }
  s += c.valid() ? "valid: yes\n" : "valid: no (" + c.reason + ")\n";
  const double d = c.diagonal > 0 ? c.diagonal : kNaN;
  auto row = [&](const char* name, const std::string& value) {
    std::snprintf(line, sizeof line, "  %-30s %s\n", name, value.c_str());
    s += line;
  };
  s += "measures (distances relative to the model's bbox diagonal " + format_number(c.diagonal) +
       "):\n";
  row("cage faces, vertices", std::to_string(c.faces) + ", " + std::to_string(c.vertices));
  row("face ratio cage/model", format_number(c.face_ratio));
  row("volume ratio cage/model",
      c.model_closed ? format_number(c.volume_ratio, "%.3f") : "n/a (open model)");
  row("volume ratio cage/hull", format_number(c.hull_volume_ratio, "%.3f"));
  row("Hausdorff cage->model", format_number(c.hausdorff_cage_to_model));
  row("Hausdorff model->cage", format_number(c.hausdorff_model_to_cage));
  row("mean distance cage->model", format_number(c.mean_distance_cage_to_model));
  row("min cage-model distance",
      format_number(c.min_distance / d) + " (absolute " + format_number(c.min_distance) + ")");
  row("min angle (degrees)", format_number(c.min_angle_deg, "%.2f"));
  row("max aspect ratio", format_number(c.max_aspect_ratio, "%.3f"));
  row("time", format_number(c.seconds, "%.3f") + " s (" + std::to_string(c.threads) +
                  (c.threads == 1 ? " thread)" : " threads)"));
  std::string phases;
  for (const auto& [phase, seconds] : c.phase_seconds) {
    phases += (phases.empty() ? "" : ", ") + phase + " " + format_number(seconds, "%.3f");
  }
  if (!phases.empty()) row("  by phase", phases);
  return s;
}

}  // namespace autocage
