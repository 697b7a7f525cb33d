// Model-aware cage decimation: edge collapses in the manner of QSlim (Garland and Heckbert 1997),
// each one tested against the model instead of made to contain the old cage.
//
// Validity. Collapsing edge (u, v) to w replaces the star (the faces around u and v) by the fan
// from w over the star's boundary. The new cage is valid if the link condition holds, no new face
// turns against the star or is a sliver, the fan meets no other face of the cage (nor itself),
// keeps the clearance from the model, and no model point changes sides. For the last: the old
// star and the reversed fan bound a closed surface S, and a point's winding number about the new
// cage is its old one less its winding number about S. Neither the star nor the fan meets the
// model, so each connected piece of the model lies wholly on one side of S: its winding number
// about S is that of any of its vertices, and it is 0 for a piece that does not fit in S's box
// (S's inside lies within its hull). So one vertex of each piece that fits in the box decides
// (model_pieces.h), by a sum of solid angles over S's few triangles; and a node of the pieces'
// tree whose box no triangle of S meets lies wholly on one side, so its centre decides for all
// its pieces (a soup of a million triangles would otherwise be asked piece by piece).
//
// Start. Every vertex first moves down the line to its nearest model point, to the target
// distance or half way, as far as the cage stays valid (tested as a collapse is): the shell's
// staircase settles onto the offset surface, and the fans of the first collapses run along it.
//
// Cost and placement. Every cage vertex starts with the quadric of the plane tangent to the model's
// offset surface at the target distance where the line from the vertex to its nearest model point
// meets it, weighted by the vertex's area, and the planes of the model triangles nearest to it
// among the vertices, moved out by the target, weighted by their area (the floor of a concavity the
// cage spans lends its planes to the vertices above it, whose tangent planes face the walls; a
// triangle that the vertex sees from inside the model, on a part hidden within another, lends
// none); a collapse adds its ends' quadrics. The new vertex goes to the quadric's minimum
// (directions the quadric barely constrains keep the edge's midpoint), moved back to within `reach`
// edge lengths of the midpoint. The cost is the quadric's error there plus what the quadrics cannot
// see, measured on the fan: its bulge, how much further from the model a face's centroid is than
// its corners (a face across a concavity). Edges are taken cheapest first, queued at the quadric's
// error plus the dearer of what the fans last measured at its ends added (a collapse nearby changes
// a fan little, and most edges queued at the error alone come back dearer once measured): a
// placement is priced in full before it is tested, and one dearer than the next edge in the queue
// sends its edge back at that price untested, to be tested when its turn comes.
//
// Fallbacks. A fan over a convex part comes too near the model where its vertex sits on the
// target: the placements are then lifted, the quadric's minimum with its planes moved out by a
// lift (the vertex follows the offset surface outward), the midpoint along the star's normal,
// lifts doubling from near the one its ends needed (neighbours need about the same) up to
// `max_lift` clearances, the lowest passing one refined by bisection. Last comes the progressive
// hull's placement (decimate.h) near the edge, its linear program solved only then: it contains
// the old cage, which keeps the model inside and no nearer than the cage was, so only the cage
// itself is tested; being beyond all of the old cage, it is then moved back toward the quadric's
// minimum as far as a point passes every test. An edge with no placement left waits until its
// star changes. If every edge waits above the budget, the lifts may reach half the edge and the
// progressive hull anywhere it reaches, so the budget is met wherever decimate_cage would meet it.
//
// Tests, cheapest and likeliest to refuse first: the fan's shape, its clearance (a face whose
// corners are far enough from the model for its size needs no search; the model triangles near
// the new vertex's are the search's first bound), the rest of the cage (faces wholly on one side
// of a fan face's plane set aside before the exact test), the model's pieces.
//
// Lowering the farthest faces (lower_farthest): the cage is split where it is farthest from the
// model, and the collapser, its new vertices pinned (moved down first, then never collapsed),
// takes the faces back elsewhere. Its planes skip the hidden-part test: a ray for every model
// triangle sampled, for a collapser that makes a handful of collapses.
//
// Two threads: a cage of thousands of faces is settled and decimated in two halves at once, each
// kept to its side of a plane by a band where neither changes anything (cage_halves.h), then
// joined and finished as a whole (see ModelDecimation).
#include "core/decimate_to_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>

#include "core/cage_halves.h"
#include "core/collapse_mesh.h"
#include "core/collapse_placement.h"
#include "core/far_faces.h"
#include "core/geometry.h"
#include "core/model_pieces.h"

namespace autocage {

namespace {

// Squared distance to a set of weighted planes: x' A x - 2 b . x + c, with x about an origin.
// m, the sum of w n, lets the planes all move out along their normals by the same distance:
// n . x = d + lift gives b + lift m.
struct Quadric {
  Mat3 A = Mat3::Zero();
  Vec3 b = Vec3::Zero();
  Vec3 m = Vec3::Zero();
  double c = 0;
  double weight = 0;  // of all planes

  static Quadric plane(const Vec3& n, double d, double weight) {
    Quadric q;
    q.A = weight * n * n.transpose();
    q.b = weight * d * n;
    q.m = weight * n;
    q.c = weight * d * d;
    q.weight = weight;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    A += o.A;
    b += o.b;
    m += o.m;
    c += o.c;
    weight += o.weight;
    return *this;
  }
  double error(const Vec3& x) const { return std::max(0.0, x.dot(A * x) - 2 * b.dot(x) + c); }
};

// The minimum of a quadric near `from` with its planes moved out by a lift: from + P (b + lift m
// - A from), P the pseudo-inverse of A that ignores directions of curvature below 1e-3 of the
// largest (those keep from's coordinate). Linear in the lift: base + lift * rise.
struct Minimum {
  Vec3 base = Vec3::Zero(), rise = Vec3::Zero();

  Minimum() = default;
  Minimum(const Quadric& q, const Vec3& from) : base(from) {
    Eigen::SelfAdjointEigenSolver<Mat3> eig;
    eig.computeDirect(q.A);
    const Vec3& lambda = eig.eigenvalues();
    const double top = lambda.maxCoeff();
    if (!(top > 0)) return;
    const Vec3 r = q.b - q.A * from;
    for (int k = 0; k < 3; ++k) {
      if (lambda[k] > 1e-3 * top) {
        const Vec3 e = eig.eigenvectors().col(k);
        base += (e.dot(r) / lambda[k]) * e;
        rise += (e.dot(q.m) / lambda[k]) * e;
      }
    }
  }
  Vec3 at(double lift) const { return base + lift * rise; }
};

// The progressive hull's placement is taken before every edge is stuck only this near the edge's
// midpoint, in edge lengths: further out it is a spike.
constexpr double kHullReach = 1.0;

enum class Refusal { None, Shape, Crossing, Clearance, Swept };

// A fan face's plane, to set aside cheaply the faces of the cage that lie wholly on one side of
// it. The margin dwarfs both the rounding of n . (x - a) and the dead zone of the orientation
// signs of mesh_faces_conflict (geometry.cpp), whose planes are those of the same corners in the
// same order: a face it finds apart, mesh_faces_conflict finds apart too.
struct SidePlane {
  Vec3 a, n;
  double ab2_ac2;
  SidePlane(const Vec3& a0, const Vec3& a1, const Vec3& a2)
      : a(a0),
        n((a1 - a0).cross(a2 - a0)),
        ab2_ac2((a1 - a0).squaredNorm() * (a2 - a0).squaredNorm()) {}
  // -1 or 1: x lies certainly on that side; 0: too near to tell.
  int side(const Vec3& x) const {
    const Vec3 d = x - a;
    const double s = n.dot(d);
    if (s * s <= 1e-18 * ab2_ac2 * d.squaredNorm()) return 0;
    return s > 0 ? 1 : -1;
  }
  // Does face g (of positions V) lie apart from `face` (the face of this plane), its corners
  // other than those they share on one side? Not decided for faces sharing two corners or more.
  bool apart(const std::vector<Vec3>& V, const Tri& face, const Tri& g) const {
    int sign = 0, shared = 0;
    for (int x : g) {
      if (x == face[0] || x == face[1] || x == face[2]) {
        ++shared;
        continue;
      }
      const int s = side(V[x]);
      if (s == 0 || (sign != 0 && s != sign)) return false;
      sign = s;
    }
    return shared <= 1 && sign != 0;
  }
};

// At most about this many model triangles lend their planes to the quadrics (add_model_planes).
constexpr long kMostModelPlanes = 1 << 14;

// The live vertices of a cage in bins of about its mean edge length, for nearest-vertex
// searches.
class VertexGrid {
 public:
  VertexGrid(const std::vector<Vec3>& V, const std::vector<std::vector<int>>& vf) {
    double length = 0;
    int edges = 0;
    for (size_t x = 0; x < V.size(); ++x) {
      if (vf[x].empty()) continue;
      box_.extend(V[x]);
      ++edges;
    }
    if (edges == 0) return;
    // The bins' size from the box and the count: about one vertex per bin of a surface.
    const Vec3 e = box_.extent();
    const double area = 2 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
    length = std::sqrt(std::max(area, 1e-300) / edges);
    cell_ = std::max(length, 1e-12 * box_.diagonal());
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(e[a] / cell_) + 1);
    bins_.assign(static_cast<size_t>(n_[0]) * n_[1] * n_[2], {});
    for (size_t x = 0; x < V.size(); ++x) {
      if (!vf[x].empty()) bins_[index(key(V[x]))].push_back(static_cast<int>(x));
    }
  }

  // The vertex nearest to p (-1: none): rings of bins outward until a found vertex is nearer
  // than anything beyond the ring.
  int nearest(const std::vector<Vec3>& V, const Vec3& p) const {
    if (bins_.empty()) return -1;
    const std::array<int, 3> k = key(p);
    int best = -1;
    double best_sq = std::numeric_limits<double>::infinity();
    const int most = std::max({n_[0], n_[1], n_[2]});
    for (int r = 0; r <= most; ++r) {
      for (int i = k[0] - r; i <= k[0] + r; ++i) {
        for (int j = k[1] - r; j <= k[1] + r; ++j) {
          for (int l = k[2] - r; l <= k[2] + r; ++l) {
            if (std::max({std::abs(i - k[0]), std::abs(j - k[1]), std::abs(l - k[2])}) != r) {
              continue;  // inside the ring: seen
            }
            if (i < 0 || j < 0 || l < 0 || i >= n_[0] || j >= n_[1] || l >= n_[2]) continue;
            for (int x : bins_[index({i, j, l})]) {
              const double d = (V[x] - p).squaredNorm();
              if (d < best_sq) {
                best_sq = d;
                best = x;
              }
            }
          }
        }
      }
      // Anything beyond ring r is more than r cells away (p lies in its own bin or off the grid).
      const double beyond = r * cell_;
      if (best >= 0 && best_sq <= beyond * beyond) break;
    }
    return best;
  }

 private:
  std::array<int, 3> key(const Vec3& p) const {
    std::array<int, 3> k{};
    for (int a = 0; a < 3; ++a) {
      k[a] = std::clamp(static_cast<int>(std::floor((p[a] - box_.min[a]) / cell_)), 0, n_[a] - 1);
    }
    return k;
  }
  size_t index(const std::array<int, 3>& k) const {
    return (static_cast<size_t>(k[2]) * n_[1] + k[1]) * n_[0] + k[0];
  }

  Aabb box_;
  double cell_ = 1;
  std::array<int, 3> n_ = {0, 0, 0};
  std::vector<std::vector<int>> bins_;
};

void add_stats(ModelDecimateStats& to, const ModelDecimateStats& from) {
  to.collapses += from.collapses;
  to.hull_collapses += from.hull_collapses;
  to.attempts += from.attempts;
  to.refused_link += from.refused_link;
  to.refused_shape += from.refused_shape;
  to.refused_crossing += from.refused_crossing;
  to.refused_clearance += from.refused_clearance;
  to.refused_swept += from.refused_swept;
  to.stuck += from.stuck;
  to.unbounded = to.unbounded || from.unbounded;
}

class Collapser {
 public:
  // hidden: a model triangle seen from inside the model lends no plane (seen_from_inside, a ray
  // for each; the lowering's collapsers, which make a few collapses each, go without).
  Collapser(const Mesh& cage, const TriangleBvh& model, std::shared_ptr<const ModelPieces> pieces,
            const ModelDecimateOptions& options, double diagonal, bool hidden = true)
      : model_(&model),
        pieces_(std::move(pieces)),
        cage_(cage),
        version_(cage.V.size(), 0),
        lift_(cage.V.size(), 0.0),
        fan_added_(cage.V.size(), 0.0),
        options_(options),
        parked_at_(cage.V.size()),
        hidden_(hidden) {
    origin_ = model.bounds().center();
    clearance_ = options.clearance * diagonal;
    target_ =
        (options.target > 0 ? options.target : kTargetClearances * options.clearance) * diagonal;
    scale_ = bounding_box(cage.V).diagonal();
    tan_min_angle_ = std::tan(std::clamp(options.min_angle_deg, 0.0, 89.0) * M_PI / 180.0);
    cage_.rebuild_tree();
    set_quadrics();
  }

  // A copy kept to `region`: it moves only vertices whose stars lie inside it, and collapses only
  // edges whose stars do, to places inside.
  Collapser(const Collapser& whole, const Region& region) : Collapser(whole) {
    region_ = region;
    cage_.rebuild_tree();  // the copy's own, over its own faces
  }

  // Settles the vertices onto the offset surface (settle_on_target) and queues every edge: the
  // collapses may begin.
  void start() {
    settle_on_target();
    cage_.rebuild_tree();
    requeue_all();
  }

  // The cage that collapsers `a` and `b`, kept to the two halves of `cage` (the cage both
  // started from), leave together: each half's vertices, with their quadrics and distances, and
  // faces as its collapser left them. A face one half changed had all its vertices inside that
  // half, so the other half left it as it was. The vertices neither half could settle (their
  // stars reached into the band) settle now.
  Collapser(const Mesh& cage, const Collapser& a, const Collapser& b) : Collapser(a) {
    cage_ = CollapseMesh(cage, a.cage_, b.cage_, b.region_);
    for (size_t x = 0; x < cage_.V.size(); ++x) {
      if (!b.region_.holds(cage.V[x])) continue;
      Q_[x] = b.Q_[x];
      lift_[x] = b.lift_[x];
      fan_added_[x] = b.fan_added_[x];
      distance_[x] = b.distance_[x];
      face_of_[x] = b.face_of_[x];
      goal_[x] = b.goal_[x];
    }
    std::fill(version_.begin(), version_.end(), 0);
    region_ = Region{};
    add_stats(stats_, b.stats_);
    cage_.rebuild_tree();
    start();
  }

  // The cage that collapsers `a` and `b` leave together, as above, without the bookkeeping.
  static Mesh joined_mesh(const Mesh& cage, const Collapser& a, const Collapser& b) {
    return CollapseMesh::joined(cage, a.cage_, b.cage_, b.region_);
  }

  // Only the pinned vertices (by vertex, nonzero) settle, each as far as a quarter of the way
  // down, and no edge at one collapses: set before start().
  void pin(std::vector<char> pinned) { pinned_ = std::move(pinned); }
  const Vec3& position(int x) const { return cage_.V[x]; }

  bool done() const { return done(options_.faces); }
  // At most `stop` faces are left, or nothing can collapse (a collapser kept to a region stops
  // when its queue runs out; the whole cage's goes unbounded first).
  bool done(int stop) const {
    return cage_.face_count <= stop || (queue_.empty() && (unbounded_ || region_.axis >= 0));
  }
  int faces() const { return cage_.face_count; }
  const ModelDecimateStats& stats() const { return stats_; }

  // Collapses cheapest first until at most `stop` faces are left or nothing can collapse, at
  // most `max_collapses` of them; returns how many it made.
  int step(int max_collapses) { return collapse_until(options_.faces, max_collapses); }
  int collapse_until(int stop, int max_collapses) {
    StepCollapses step(max_collapses);
    return collapse_until(stop, step);
  }
  // The same, each collapse taken from `step`, which the other half may share.
  int collapse_until(int stop, StepCollapses& step) {
    int made = 0;
    while (!done(stop)) {
      if (queue_.empty()) {
        // Every edge waits above the budget: the lifts and the progressive hull go further.
        unbounded_ = stats_.unbounded = true;
        requeue_all();
        continue;
      }
      const Entry e = queue_.top();
      const bool gone = !cage_.vertex_alive[e.u] || !cage_.vertex_alive[e.v];
      if (gone || version_[e.u] != e.version_u || version_[e.v] != e.version_v ||
          !in_region(e.u, e.v)) {
        queue_.pop();
        continue;
      }
      if (!step.take()) break;
      queue_.pop();
      if (!attempt(e)) {
        step.give_back();
        continue;
      }
      ++made;
      if (cage_.face_count <= cage_.tree_faces / 2) cage_.rebuild_tree();
    }
    return made;
  }

  Mesh mesh() const { return cage_.compact(); }

  // The next `most` collapses collapse_until would try, from a copy of the queue (whether each is
  // then allowed is only known when it is tried).
  std::vector<QueuedCollapse> peek(int most) const {
    std::vector<QueuedCollapse> out;
    std::priority_queue<Entry> queue = queue_;
    while (static_cast<int>(out.size()) < most && !queue.empty()) {
      const Entry e = queue.top();
      queue.pop();
      if (!cage_.vertex_alive[e.u] || !cage_.vertex_alive[e.v]) continue;
      if (version_[e.u] != e.version_u || version_[e.v] != e.version_v) continue;
      if (!in_region(e.u, e.v)) continue;
      out.push_back({cage_.V[e.u], cage_.V[e.v], e.w, e.cost});
    }
    return out;
  }

 private:
  // The model triangle nearest to a point and its distance (face -1: not measured). The model
  // does not change, so a placement measured once is known for good.
  struct Nearest {
    Vec3 at = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    double distance = 0;
    int face = -1;
  };

  struct Entry {
    double cost;  // the queue's order
    Vec3 w;       // the placement it was priced at
    double lift;  // and the distance its planes were moved out by
    int u, v;
    int version_u, version_v;
    bool repriced;  // sent back at the price of an allowed placement, w
    bool hull;      // w is the progressive hull's
    Nearest near;   // the model's nearest point to w, if it was measured (repriced)
    double price;   // w's: the quadric's error, or if repriced the full price (the cost)
    bool operator<(const Entry& o) const { return cost > o.cost; }  // min-heap
  };

  // Where a placement starts from before its lift: the quadric's minimum (moved out with its
  // planes) or the edge's midpoint (along the star's normal); or the progressive hull's.
  enum class Base { Minimum, Middle, Hull };
  struct Placement {
    double cost;
    Vec3 w;
    double lift;
    Base base;
    bool hull() const { return base == Base::Hull; }
  };

  // The model's nearest point to p, knowing that the model is at most `bound` away (the distance
  // is 1-Lipschitz: a point's bound is a nearby point's distance plus the way there, or its
  // distance to any one model triangle), which lets the search drop most of the model at once. A
  // bound that rounding made shorter finds nothing: searched again.
  TriangleBvh::Closest nearest(const Vec3& p, double bound) const {
    const double reach = bound * (1 + 1e-9);
    const TriangleBvh::Closest c = model_->closest_point(p, reach * reach);
    return c.face < 0 ? model_->closest_point(p) : c;
  }
  double distance(const Vec3& p, double bound) const {
    return std::sqrt(nearest(p, bound).distance_sq);
  }
  // The distance from p to the model triangle nearest to vertex x: a bound on p's distance.
  double bound_by_face(const Vec3& p, int x) const { return distance_to_face(p, face_of_[x]); }
  double distance_to_face(const Vec3& p, int f) const {
    if (f < 0) return std::numeric_limits<double>::infinity();
    const Mesh& m = model_->mesh();
    const Tri& t = m.F[f];
    return std::sqrt(point_triangle_distance_sq(p, m.V[t[0]], m.V[t[1]], m.V[t[2]]));
  }

  // Each vertex's quadric: the plane tangent to the offset surface at the target distance, on the
  // line from the vertex to its nearest model point, weighted by a third of its faces' area.
  void set_quadrics() {
    const int n = static_cast<int>(cage_.V.size());
    Q_.assign(n, Quadric{});
    distance_.assign(n, 0.0);
    face_of_.assign(n, -1);
    std::vector<double> area(n, 0.0);
    std::vector<Vec3> normal(n, Vec3::Zero());
    goal_.assign(n, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
    for (const Tri& t : cage_.F) {
      const Vec3 c = (cage_.V[t[1]] - cage_.V[t[0]]).cross(cage_.V[t[2]] - cage_.V[t[0]]);
      for (int x : t) {
        area[x] += c.norm() / 6;
        normal[x] += c;
      }
    }
#pragma omp parallel for schedule(dynamic, 64)
    for (int x = 0; x < n; ++x) {
      if (cage_.vf[x].empty()) continue;
      const TriangleBvh::Closest c = model_->closest_point(cage_.V[x]);
      Vec3 dir = cage_.V[x] - c.point;
      const double d = dir.norm();
      distance_[x] = d;
      face_of_[x] = c.face;
      if (c.face < 0 || !(d > 1e-9 * scale_)) {
        dir = normal[x];
        if (!(dir.norm() > 0)) continue;
      }
      dir.normalize();
      const Vec3 foot = c.face < 0 ? cage_.V[x] : c.point;
      Q_[x] = Quadric::plane(dir, dir.dot(foot - origin_) + target_, area[x]);
      if (c.face >= 0) goal_[x] = foot + target_ * dir;
    }
    add_model_planes();
  }

  // Moves each vertex (in order) whose star lies in the region, once, to its goal, the point at
  // the target distance on the line to its nearest model point, or half way, as far as the cage
  // stays valid: the shell's staircase comes down onto the offset surface before any collapse. A
  // vertex's move is tested as a collapse's is, its star standing for both the old faces and the
  // new fan. (Moving a vertex toward its nearest model point keeps that point its nearest: the
  // quadric's plane stays.)
  void settle_on_target() {
    for (size_t i = 0; i < cage_.V.size(); ++i) {
      const int x = static_cast<int>(i);
      if (cage_.vf[x].empty() || !goal_[x].allFinite() || !star_in_region(x)) continue;
      if (!pinned_.empty() && !pinned_[x]) continue;
      const Vec3 goal = goal_[x];
      goal_[x] = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // tried
      if (!(distance_[x] > target_ * (1 + 1e-6))) continue;
      around_ = cage_.vf[x];
      fan_u_ = x;
      fan_.clear();
      for (int f : around_) fan_.push_back({f, cage_.F[f]});
      cage_.mark_star(around_);
      set_up();
      hot_ = 0;
      const Vec3 old = cage_.V[x];
      // A pinned vertex, with the whole cage settled around it, tries smaller steps too.
      static const std::vector<double> kSteps = {1.0, 0.5}, kPinnedSteps = {1.0, 0.75, 0.5, 0.25};
      for (double t : pinned_.empty() ? kSteps : kPinnedSteps) {
        cage_.V[x] = old + t * (goal - old);
        if (region_.holds(cage_.V[x]) && test_fan(x, old, false, false) == Refusal::None) {
          distance_[x] = fan_u_distance_;
          face_of_[x] = fan_u_face_;
          for (int f : around_) cage_.update_box(f);
          break;
        }
        cage_.V[x] = old;
      }
    }
  }

  // To each vertex's quadric, the planes of the model triangles nearest to it among the cage's
  // vertices, moved out toward it by the target and weighted by their area: the offset surface
  // below the vertex as QSlim would see it, concavities the cage spans included (their floors
  // are nearest to the vertices above them, not to the walls the tangent planes face), but for
  // triangles the vertex sees from inside the model (seen_from_inside). A model of many
  // triangles gives an even sample of them, each standing for its share.
  void add_model_planes() {
    const Mesh& model = model_->mesh();
    const long total = static_cast<long>(model.F.size());
    const long stride = std::max(1L, (total + kMostModelPlanes - 1) / kMostModelPlanes);
    const long count = (total + stride - 1) / stride;
    const VertexGrid grid(cage_.V, cage_.vf);
    std::vector<int> owner(count, -1);
    std::vector<Quadric> plane(count);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < count; ++i) {
      const Tri& t = model.F[i * stride];
      const Vec3 &a = model.V[t[0]], &b = model.V[t[1]], &c = model.V[t[2]];
      Vec3 n = (b - a).cross(c - a);
      const double twice_area = n.norm();
      if (!(twice_area > 0)) continue;
      const Vec3 centre = (a + b + c) / 3;
      const int x = grid.nearest(cage_.V, centre);
      if (x < 0) continue;
      n /= twice_area;
      if (n.dot(cage_.V[x] - centre) < 0) n = -n;
      if (hidden_ && seen_from_inside(centre, cage_.V[x])) continue;
      owner[i] = x;
      plane[i] = Quadric::plane(n, n.dot(centre - origin_) + target_,
                                0.5 * twice_area * static_cast<double>(stride));
    }
    for (long i = 0; i < count; ++i) {
      if (owner[i] >= 0) Q_[owner[i]] += plane[i];
    }
  }

  // Does the way from model point p (just off it) to cage vertex x first cross a model face from
  // its inside (a face whose outward side faces x)? Then p lies within the model's solid: on a
  // part hidden inside another, or on the side of a face that looks inward. Such a triangle is
  // not of the surface the cage wraps, and its plane, lent to x, would pull the cage in toward
  // it. Only the quadrics depend on the answer (an inconsistently oriented model may get it
  // wrong), never whether a collapse is allowed.
  bool seen_from_inside(const Vec3& p, const Vec3& x) const {
    const Vec3 from = p + 1e-3 * (x - p);  // off p's own triangle, rounding and all
    const TriangleBvh::Hit hit = model_->first_hit(from, x);
    if (hit.face < 0) return false;
    const Mesh& m = model_->mesh();
    const Tri& t = m.F[hit.face];
    const Vec3 normal = (m.V[t[1]] - m.V[t[0]]).cross(m.V[t[2]] - m.V[t[0]]);
    return normal.dot(x - from) > 0;
  }

  Quadric sum(int u, int v) const {
    Quadric q = Q_[u];
    q += Q_[v];
    return q;
  }

  // Where the quadric's minimum with its planes moved out by `lift` is, moved back to within
  // reach of the edge's midpoint.
  Vec3 within_reach(const Minimum& minimum, double lift, int u, int v) const {
    const Vec3 mid = 0.5 * (cage_.V[u] + cage_.V[v]) - origin_;
    Vec3 w = minimum.at(lift);
    const double reach = options_.reach * (cage_.V[u] - cage_.V[v]).norm();
    const double off = (w - mid).norm();
    if (off > reach) w = mid + (reach / off) * (w - mid);
    return w + origin_;
  }

  // The lift an edge's collapse starts from: three quarters of the larger of its ends'.
  double start_lift(int u, int v) const { return 0.75 * std::max(lift_[u], lift_[v]); }

  // Prices edge (u, v) at the quadric's minimum, lifted by start_lift(), and queues it at that
  // price plus the dearer of its ends' fan_added_.
  void push(int u, int v) {
    if (!region_.holds(cage_.V[u]) || !region_.holds(cage_.V[v])) return;
    if (!pinned_.empty() && (pinned_[u] || pinned_[v])) return;
    const Quadric q = sum(u, v);
    const double lift = start_lift(u, v);
    const Vec3 w = within_reach(Minimum(q, 0.5 * (cage_.V[u] + cage_.V[v]) - origin_), lift, u, v);
    const double error = q.error(w - origin_);
    Entry e{error, w, lift, u, v, version_[u], version_[v], false, false, {}, error};
    e.cost += std::max(fan_added_[u], fan_added_[v]);
    queue_.push(e);
  }

  // Every live edge priced anew into the queue, none parked.
  void requeue_all() {
    queue_ = {};
    parked_.clear();
    for (auto& list : parked_at_) list.clear();
    cage_.for_each_edge([&](int a, int b) { push(a, b); });
  }

  // The star's normal (its faces' vector area, unit; zero if it has none) into up_.
  void set_up() {
    up_ = Vec3::Zero();
    for (int f : around_) {
      const Tri& t = cage_.F[f];
      up_ += (cage_.V[t[1]] - cage_.V[t[0]]).cross(cage_.V[t[2]] - cage_.V[t[0]]);
    }
    if (up_.norm() > 0) up_.normalize();
  }

  // The placements to try for the entry's edge, cheapest first, the progressive hull's last.
  void placements(const Entry& e) {
    const int u = e.u, v = e.v;
    set_minimum(u, v);
    tries_.clear();
    const double edge = (cage_.V[u] - cage_.V[v]).norm();
    const double most = unbounded_ ? 0.5 * edge + 0.5 * clearance_ : options_.max_lift * clearance_;
    for (double lift = e.lift;; lift = std::max(2 * lift, 0.5 * clearance_)) {
      tries_.push_back(lift == e.lift && !e.repriced
                           ? Placement{e.price, e.w, e.lift, Base::Minimum}
                           : placement(Base::Minimum, lift, u, v));
      if (up_.norm() > 0) tries_.push_back(placement(Base::Middle, lift, u, v));
      if (lift > most) break;
    }
    std::stable_sort(tries_.begin(), tries_.end(),
                     [](const Placement& a, const Placement& b) { return a.cost < b.cost; });
  }

  // The edge's quadric and its minimum into quadric_ and minimum_.
  void set_minimum(int u, int v) {
    quadric_ = sum(u, v);
    minimum_ = Minimum(quadric_, 0.5 * (cage_.V[u] + cage_.V[v]) - origin_);
  }

  // The progressive hull's placement p (allowed) moved back toward the quadric's minimum as far as
  // the collapse stays allowed, to within an eighth of the way. The hull's point contains the old
  // cage, so it lies beyond all of it, often far from the model; a point short of it must pass
  // every test. The fan (and if `measure`, its measures) are left for the one returned.
  Placement short_of_hull(const Placement& p, int u, int v, bool measure) {
    set_minimum(u, v);
    const Vec3 from = within_reach(minimum_, 0.0, u, v);
    Placement best = p;
    double lo = 0, hi = 1;
    bool last_passed = false;  // the fan left is the last point tried's
    for (int k = 0; k < 3; ++k) {
      const double t = 0.5 * (lo + hi);
      const Vec3 w = from + t * (p.w - from);
      ++stats_.attempts;
      const Refusal r = test(u, v, w, false, measure);
      last_passed = r == Refusal::None;
      if (last_passed) {
        hi = t;
        best = {quadric_.error(w - origin_), w, 0.0, Base::Minimum};
      } else {
        count(r);
        lo = t;
      }
    }
    if (!last_passed) test(u, v, best.w, best.hull(), measure);
    return best;
  }

  // The progressive hull's placement of the edge being tried, if it is within reach (the last
  // resort: its linear program is solved only when every other placement was refused).
  bool hull_placement(int u, int v, Placement* p) const {
    Vec3 w;
    if (!hull_collapse_point(cage_.V, cage_.F, around_, shared_, u, v, scale_, &w)) return false;
    const double edge = (cage_.V[u] - cage_.V[v]).norm();
    if (!unbounded_ && (w - 0.5 * (cage_.V[u] + cage_.V[v])).norm() > kHullReach * edge) {
      return false;
    }
    *p = {quadric_.error(w - origin_), w, 0.0, Base::Hull};
    return true;
  }

  // A placement of the edge being tried (placements() set quadric_ and minimum_, attempt() up_).
  Placement placement(Base base, double lift, int u, int v) const {
    const Vec3 w = base == Base::Minimum ? within_reach(minimum_, lift, u, v)
                                         : Vec3(0.5 * (cage_.V[u] + cage_.V[v]) + lift * up_);
    return {quadric_.error(w - origin_), w, lift, base};
  }

  // The lowest lift between `low` (too near) and p's that passes, to within a quarter of the
  // gap: a doubling step may overshoot by as much as the lift itself.
  Placement lowest_lift(Placement p, double low, int u, int v) {
    for (int k = 0; k < 2; ++k) {
      const double lift = 0.5 * (low + p.lift);
      const Placement q = placement(p.base, lift, u, v);
      ++stats_.attempts;
      const Refusal r = test(u, v, q.w, false, false);
      if (r == Refusal::None) {
        p = q;
      } else {
        count(r);
        low = lift;
      }
    }
    return p;
  }

  // Are the edge's ends, and every vertex of its star, inside the region?
  bool in_region(int u, int v) const { return star_in_region(u) && star_in_region(v); }
  // Is every vertex of x's faces inside the region?
  bool star_in_region(int x) const {
    if (region_.axis < 0) return true;
    for (int f : cage_.vf[x]) {
      for (int y : cage_.F[f]) {
        if (!region_.holds(cage_.V[y])) return false;
      }
    }
    return true;
  }

  bool attempt(const Entry& e) {
    const int u = e.u, v = e.v;
    if (!cage_.gather(u, v, around_, shared_) || !cage_.link_holds(u, v)) {
      ++stats_.refused_link;
      park(u, v);
      return false;
    }
    set_up();
    // A placement found allowed before is tried first, the others only if it is refused now.
    // (The progressive hull's depends on the whole star, which may have changed: found again.)
    Vec3 again = e.w;
    if (e.repriced && (!e.hull || hull_collapse_point(cage_.V, cage_.F, around_, shared_, u, v,
                                                      scale_, &again))) {
      ++stats_.attempts;
      known_ = e.near;
      const Refusal r = test(u, v, again, e.hull, false);
      if (r == Refusal::None) {
        Placement p{e.cost, again, e.lift, e.hull ? Base::Hull : Base::Minimum};
        if (p.hull()) p = short_of_hull(p, u, v, false);
        lift_[u] = p.lift;
        commit(u, v, p.w, p.hull());
        return true;
      }
      count(r);
    }
    // The others are priced in full, and one dearer than the next edge waits for its turn.
    placements(e);
    hot_ = 0;
    // A fan too near the model at one lift is about as near at a lower one: those are skipped.
    double too_near = -1;
    for (size_t k = 0; k <= tries_.size(); ++k) {
      Placement p;
      if (k < tries_.size()) {
        p = tries_[k];
      } else if (!hull_placement(u, v, &p)) {
        break;
      }
      if (!p.hull() && p.lift <= too_near) continue;
      ++stats_.attempts;
      // Until a fan came too near the model, a placement is priced before it is tested: most
      // placements dearer than the next edge go back into the queue untested.
      if (too_near < 0) {
        const Refusal r = price_fan(u, v, p);
        if (r != Refusal::None) {
          count(r);
          continue;
        }
        if (requeue_if_dearer(e, p)) return false;
        const Refusal valid = test(u, v, p.w, p.hull(), false);
        if (valid != Refusal::None) {
          count(valid);
          if (valid == Refusal::Clearance) too_near = std::max(too_near, p.lift);
          continue;
        }
        if (p.hull()) p = short_of_hull(p, u, v, false);
        lift_[u] = p.lift;
        commit(u, v, p.w, p.hull());
        return true;
      }
      const Refusal r = test(u, v, p.w, p.hull());
      if (r != Refusal::None) {
        count(r);
        if (r == Refusal::Clearance) too_near = std::max(too_near, p.lift);
        continue;
      }
      if (!p.hull() && too_near >= 0 && p.lift >= 2 * clearance_) {
        p = lowest_lift(p, std::max(too_near, 0.5 * p.lift), u, v);
        test(u, v, p.w, false);  // fan_ and its measures for p
      }
      if (p.hull()) p = short_of_hull(p, u, v, true);
      p.cost += note_fan_cost(u, v);
      if (requeue_if_dearer(e, p)) return false;
      lift_[u] = p.lift;
      commit(u, v, p.w, p.hull());
      return true;
    }
    ++stats_.stuck;
    park(u, v);
    return false;
  }

  // Adds to p's cost what its fan's measures show (the fan must be sound first); the fan is
  // left in fan_ with the new vertex's distance.
  Refusal price_fan(int u, int v, Placement& p) {
    if (!region_.holds(p.w)) return Refusal::Shape;
    build_fan(u, v);
    const Vec3 old_u = cage_.V[u];
    cage_.V[u] = p.w;
    Refusal r = Refusal::None;
    if (!fan_sound(u, old_u)) {
      r = Refusal::Shape;
    } else {
      measure_u(old_u);
      measure_fan(u);
      p.cost += note_fan_cost(u, v);
    }
    cage_.V[u] = old_u;
    return r;
  }

  // A placement dearer than the next edge goes back into the queue at its price.
  bool requeue_if_dearer(const Entry& e, const Placement& p) {
    if (p.cost > e.cost * (1 + 1e-9) && !queue_.empty() && queue_.top().cost < p.cost) {
      const Nearest near{p.w, fan_u_distance_, fan_u_face_};
      queue_.push({p.cost, p.w, p.lift, e.u, e.v, version_[e.u], version_[e.v], true, p.hull(),
                   near, p.cost});
      return true;
    }
    return false;
  }

  void count(Refusal r) {
    switch (r) {
      case Refusal::Shape:
        ++stats_.refused_shape;
        break;
      case Refusal::Crossing:
        ++stats_.refused_crossing;
        break;
      case Refusal::Clearance:
        ++stats_.refused_clearance;
        break;
      case Refusal::Swept:
        ++stats_.refused_swept;
        break;
      case Refusal::None:
        break;
    }
  }

  // The fan of collapsing (u, v) (around_ and shared_ gathered) into fan_, its faces marked.
  void build_fan(int u, int v) {
    fan_u_ = u;
    cage_.build_fan(u, v, around_, shared_, fan_);
  }

  // Tests collapsing (u, v) to w (around_, shared_ and up_ set); fills fan_ and, if allowed and
  // `measure`, its measures (measure_fan).
  Refusal test(int u, int v, const Vec3& w, bool hull, bool measure = true) {
    if (!region_.holds(w)) return Refusal::Shape;
    build_fan(u, v);
    const Vec3 old_u = cage_.V[u];
    cage_.V[u] = w;
    const Refusal r = test_fan(u, old_u, hull, measure);
    cage_.V[u] = old_u;
    return r;
  }

  // No new face is a sliver or turns against its old one by a right angle, unless it still faces
  // the way the star does (a voxel staircase's riser turns that far when the fan smooths it). u
  // is at its new place, old_u where it was.
  bool fan_sound(int u, const Vec3& old_u) const {
    for (const auto& [f, t] : fan_) {
      const Tri& old = cage_.F[f];
      const Vec3 n_new = (cage_.V[t[1]] - cage_.V[t[0]]).cross(cage_.V[t[2]] - cage_.V[t[0]]);
      const Vec3& a0 = old[0] == u ? old_u : cage_.V[old[0]];
      const Vec3& a1 = old[1] == u ? old_u : cage_.V[old[1]];
      const Vec3& a2 = old[2] == u ? old_u : cage_.V[old[2]];
      const Vec3 n_old = (a1 - a0).cross(a2 - a0);
      if (n_new.dot(n_old) <= 0 && n_new.dot(up_) <= 0) return false;
      if (has_angle_below(cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]], tan_min_angle_)) {
        return false;
      }
    }
    return true;
  }

  // The fan's tests with u at its new place (old_u: where it was).
  Refusal test_fan(int u, const Vec3& old_u, bool hull, bool measure) {
    if (!fan_sound(u, old_u)) return Refusal::Shape;
    measure_u(old_u);
    // Unless the new cage contains the old one (the progressive hull's placement).
    if (!hull && !fan_clear_of_model(u)) return Refusal::Clearance;
    if (fan_meets_cage()) return Refusal::Crossing;
    if (!hull && swept(u, old_u)) return Refusal::Swept;
    if (measure) measure_fan(u);
    return Refusal::None;
  }

  // Does every fan face keep the clearance from the model (u at its new place, measured)?
  bool fan_clear_of_model(int u) {
    if (fan_u_distance_ <= clearance_) return false;
    // The face that came too near last is likeliest to again. A face whose corners are all
    // further from the model than the clearance plus the furthest any of its points is from its
    // nearest corner (at most its longest edge / sqrt 3) is clear without a search.
    const int n = static_cast<int>(fan_.size());
    for (int i = 0; i < n; ++i) {
      const int k = (hot_ + i) % n;
      const Tri& t = fan_[k].second;
      double nearest = std::numeric_limits<double>::infinity(), longest = 0;
      for (int j = 0; j < 3; ++j) {
        nearest = std::min(nearest, t[j] == u ? fan_u_distance_ : distance_[t[j]]);
        longest = std::max(longest, (cage_.V[t[j]] - cage_.V[t[(j + 1) % 3]]).squaredNorm());
      }
      if (nearest - std::sqrt(longest / 3) > clearance_ * (1 + 1e-9)) continue;
      if (model_->triangle_within(cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]], clearance_)) {
        hot_ = k;
        return false;
      }
    }
    return true;
  }

  // Does a fan face meet another, or a face of the cage beyond the star?
  bool fan_meets_cage() {
    fan_boxes_.clear();
    fan_planes_.clear();
    Aabb fan_box;
    for (const auto& [f, t] : fan_) {
      fan_boxes_.push_back(triangle_box(cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]]));
      fan_box.extend(fan_boxes_.back());
      fan_planes_.emplace_back(cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]]);
    }
    for (size_t i = 0; i < fan_.size(); ++i) {
      for (size_t j = i + 1; j < fan_.size(); ++j) {
        if (overlap(fan_boxes_[i], fan_boxes_[j]) &&
            mesh_faces_conflict(cage_.V, fan_[i].second, fan_[j].second)) {
          return true;
        }
      }
    }
    // Faces beyond the star have not moved, so the tree's boxes hold them.
    return cage_.tree.any_of(fan_box, [&](int g) {
      if (cage_.in_star(g)) return false;
      const Aabb& box = cage_.tree.box(g);
      for (size_t i = 0; i < fan_.size(); ++i) {
        if (overlap(fan_boxes_[i], box) &&
            !fan_planes_[i].apart(cage_.V, fan_[i].second, cage_.F[g]) &&
            mesh_faces_conflict(cage_.V, fan_[i].second, cage_.F[g])) {
          return true;
        }
      }
      return false;
    });
  }

  // Would a piece of the model change sides (see the top)? The old star has u at old_u.
  bool swept(int u, const Vec3& old_u) const {
    Aabb box;
    for (int f : around_) {
      for (int x : cage_.F[f]) box.extend(x == u ? old_u : cage_.V[x]);
    }
    box.extend(cage_.V[u]);
    const Mesh& model = model_->mesh();
    auto at = [&](int x) -> const Vec3& { return x == u ? old_u : cage_.V[x]; };
    auto outside = [&](const Vec3& p) {
      double sum = 0;
      for (int f : around_) {
        const Tri& t = cage_.F[f];
        sum += solid_angle(p, at(t[0]), at(t[1]), at(t[2]));
      }
      for (const auto& [f, t] : fan_) {
        sum -= solid_angle(p, cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]]);
      }
      return std::abs(sum) < 2 * M_PI;  // winding number 0, not +-1
    };
    // A box that no face of S meets lies wholly on one side of it: its centre decides for all
    // the pieces in it.
    auto decide = [&](const Aabb& b) {
      for (int f : around_) {
        const Tri& t = cage_.F[f];
        if (triangle_may_meet_box(at(t[0]), at(t[1]), at(t[2]), b)) return 0;
      }
      for (const auto& [f, t] : fan_) {
        if (triangle_may_meet_box(cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]], b)) return 0;
      }
      return outside(b.center()) ? 1 : -1;
    };
    return !pieces_->for_each_inside(box, decide,
                                     [&](int vertex) { return outside(model.V[vertex]); });
  }

  // The new vertex's distance from the model and its nearest model triangle, with u at its new
  // place (old_u: where it was).
  void measure_u(const Vec3& old_u) {
    const int u = fan_u_;
    if (known_.face >= 0 && known_.at == cage_.V[u]) {
      fan_u_distance_ = known_.distance;
      fan_u_face_ = known_.face;
      return;
    }
    const TriangleBvh::Closest near_u =
        nearest(cage_.V[u], distance_[u] + (cage_.V[u] - old_u).norm());
    fan_u_distance_ = std::sqrt(near_u.distance_sq);
    fan_u_face_ = near_u.face;
    known_ = {cage_.V[u], fan_u_distance_, fan_u_face_};
  }

  // The fan's bulge with u at its new place: how much further from the model than its corners'
  // mean distance a face's centroid is (into bulge_). Each centroid's distance has an upper bound
  // from its corners' distances and nearest model triangles; only the largest bulge counts, so
  // the faces are searched from the largest bound down, and a face whose bound cannot raise the
  // bulge found so far is not searched (the margin dwarfs the searches' rounding, so the bulge is
  // the one every search would give).
  void measure_fan(int u) {
    const double du = fan_u_distance_;  // test_fan() measured it
    bulge_ = 0;
    centroids_.clear();
    for (const auto& [f, t] : fan_) {
      double corners = 0;
      for (int x : t) corners += x == u ? du : distance_[x];
      const Vec3 centroid = (cage_.V[t[0]] + cage_.V[t[1]] + cage_.V[t[2]]) / 3;
      const int x = t[0] == u ? t[1] : t[0];
      double bound = std::min(du + (centroid - cage_.V[u]).norm(),
                              distance_[x] + (centroid - cage_.V[x]).norm());
      for (int y : t) {
        bound = std::min(
            bound, y == u ? distance_to_face(centroid, fan_u_face_) : bound_by_face(centroid, y));
      }
      centroids_.push_back({centroid, bound, corners / 3});
    }
    std::sort(centroids_.begin(), centroids_.end(), [](const Centroid& a, const Centroid& b) {
      return a.bound - a.corners > b.bound - b.corners;
    });
    for (const Centroid& c : centroids_) {
      const double margin = 1e-8 * (scale_ + c.bound);
      if (c.bound - c.corners + margin <= bulge_) break;
      // A face raises the bulge only if the model is further than its corners' mean plus the
      // bulge from its centroid: a model point that near, the first one found, settles it.
      const double reach = c.corners + bulge_;
      if (model_->any_within(c.at, reach * reach)) continue;
      bulge_ = std::max(bulge_, distance(c.at, c.bound) - c.corners);
    }
  }

  // What the quadrics do not see, from measure_fan() of edge (u, v)'s fan: the bulge, weighted
  // like the quadric; noted at both ends (fan_added_).
  double note_fan_cost(int u, int v) {
    const double added = options_.bulge * quadric_.weight * bulge_ * bulge_;
    fan_added_[u] = fan_added_[v] = added;
    return added;
  }

  // Applies the collapse test() allowed, and queues the edges it changed.
  void commit(int u, int v, const Vec3& w, bool hull) {
    apply(u, v, w);
    distance_[u] = fan_u_distance_;
    face_of_[u] = fan_u_face_;
    ++stats_.collapses;
    if (hull) ++stats_.hull_collapses;
    // Every edge at u is priced again; parked edges in the ring may collapse now that their
    // star changed.
    for (int x : ring_) push(u, x);
    unpark(u, u);
    for (int x : ring_) unpark(x, u);
  }

  // Makes the collapse of (u, v) to w whose fan is fan_; the ring around u into ring_.
  void apply(int u, int v, const Vec3& w) {
    cage_.V[u] = w;
    cage_.apply(u, v, shared_, fan_);
    Q_[u] += Q_[v];
    ++version_[u];
    cage_.ring(u, ring_);
  }

  void park(int u, int v) {
    const int record = static_cast<int>(parked_.size());
    parked_.push_back({u, v, false});
    parked_at_[u].push_back(record);
    parked_at_[v].push_back(record);
  }

  // Queues the parked edges at x again, but those at `priced` (queued already).
  void unpark(int x, int priced) {
    unparking_.swap(parked_at_[x]);
    parked_at_[x].clear();
    for (int record : unparking_) {
      Parked& p = parked_[record];
      if (p.done) continue;
      p.done = true;
      if (!cage_.vertex_alive[p.u] || !cage_.vertex_alive[p.v] || p.u == priced || p.v == priced) {
        continue;
      }
      push(p.u, p.v);
    }
    unparking_.clear();
  }

  const TriangleBvh* model_;
  std::shared_ptr<const ModelPieces> pieces_;
  Region region_;             // where it may change the cage
  CollapseMesh cage_;         // the cage being collapsed
  std::vector<int> version_;  // by vertex: bumped when it moves or its quadric changes
  std::vector<Quadric> Q_;
  std::vector<double> lift_;       // by vertex: the lift its placement needed (0: an original)
  std::vector<double> fan_added_;  // by vertex: what note_fan_cost() last added to a price at it
  std::vector<double> distance_;   // by vertex: its distance from the model
  std::vector<int> face_of_;       // by vertex: the model triangle nearest to it (-1: none known)
  std::vector<Vec3> goal_;         // by vertex: where settle_on_target() moves it (NaN: tried)

  ModelDecimateOptions options_;
  Vec3 origin_ = Vec3::Zero();  // the quadrics' (the model's box centre: no rounding far out)
  double clearance_ = 0, target_ = 0, scale_ = 1, tan_min_angle_ = 0;
  bool unbounded_ = false;  // every edge waited above the budget once
  std::priority_queue<Entry> queue_;
  ModelDecimateStats stats_;

  // The edge being tried, reused by every attempt.
  std::vector<int> around_;
  int shared_[2] = {-1, -1};
  Vec3 up_ = Vec3::Zero();
  Quadric quadric_;
  Minimum minimum_;
  std::vector<Placement> tries_;
  std::vector<FanFace> fan_;
  std::vector<Aabb> fan_boxes_;
  std::vector<SidePlane> fan_planes_;
  int hot_ = 0;  // the fan face that came too near the model last
  // A fan face's centroid while measure_fan() works: its distance bound and its corners' mean.
  struct Centroid {
    Vec3 at;
    double bound, corners;
  };
  std::vector<Centroid> centroids_;
  double fan_u_distance_ = 0, bulge_ = 0;
  int fan_u_face_ = -1;  // the model triangle nearest to the new vertex
  Nearest known_;        // the last placement measured (measure_u)
  int fan_u_ = -1;       // the fan's vertex
  std::vector<int> ring_, unparking_;

  struct Parked {
    int u, v;
    bool done;  // queued again
  };
  std::vector<Parked> parked_;
  std::vector<std::vector<int>> parked_at_;  // by vertex, indices into parked_
  std::vector<char> pinned_;                 // by vertex (empty: none), see pin()
  bool hidden_;                              // see the constructor
};

}  // namespace

// A cage of kSplitFaces or more is decimated in two halves at once (cage_halves.h), each by its
// own collapser on its own copy of the cage, priced once before the copies; each half makes most
// of its share of the collapses (by its share of the faces), and one collapser on the joined
// cage makes the rest. The result does not depend on the threads.
struct ModelDecimation::Impl {
  Mesh cage;  // the input
  ModelDecimateOptions options;
  std::unique_ptr<Collapser> halves[2];   // while the halves are decimated
  std::array<int, 2> half_stop = {0, 0};  // the face count each half stops at
  std::unique_ptr<Collapser> rest;        // the whole cage, after the halves if there were any
};

ModelDecimation::ModelDecimation(const Mesh& cage, const TriangleBvh& model,
                                 const ModelDecimateOptions& options, double diagonal)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.cage = cage;
  d.options = options;
  auto pieces = std::make_shared<const ModelPieces>(model.mesh());
  auto whole = std::make_unique<Collapser>(cage, model, pieces, options, diagonal);
  const int n = static_cast<int>(cage.F.size());
  if (n < kSplitFaces || n <= options.faces) {
    whole->start();
    d.rest = std::move(whole);
    return;
  }
  // Each half settles its own vertices too; those whose stars reach into the band settle when the
  // halves join.
  const CageHalves h = split_in_halves(d.cage, kSplitBand);
  d.half_stop = half_stops(h, n, options.faces);
#pragma omp parallel for schedule(static, 1)
  for (int side = 0; side < 2; ++side) {
    d.halves[side] = std::make_unique<Collapser>(*whole, h.region[side]);
    d.halves[side]->start();
  }
}

ModelDecimation::~ModelDecimation() = default;
ModelDecimation::ModelDecimation(ModelDecimation&&) noexcept = default;
ModelDecimation& ModelDecimation::operator=(ModelDecimation&&) noexcept = default;

int ModelDecimation::step(int max_collapses) {
  Impl& d = *impl_;
  if (done() || max_collapses <= 0) return 0;
  int made = 0;
  if (d.halves[0]) {
    // The collapses asked for are shared between the halves that have any left; once neither
    // has, the joined cage makes the rest of them.
    auto open = [&](int side) { return !d.halves[side]->done(d.half_stop[side]); };
    made = collapse_in_halves(max_collapses, open, [&](int side, StepCollapses& step) {
      return d.halves[side]->collapse_until(d.half_stop[side], step);
    });
    if (open(0) || open(1)) return made;
    d.rest = std::make_unique<Collapser>(d.cage, *d.halves[0], *d.halves[1]);
    for (auto& half : d.halves) half.reset();
    if (made == max_collapses) return made;
  }
  return made + d.rest->step(max_collapses - made);
}

bool ModelDecimation::done() const {
  const Impl& d = *impl_;
  return !d.halves[0] && d.rest->done();
}

int ModelDecimation::faces() const {
  const Impl& d = *impl_;
  if (d.halves[0]) {
    const int n = static_cast<int>(d.cage.F.size());
    return n - 2 * (d.halves[0]->stats().collapses + d.halves[1]->stats().collapses);
  }
  return d.rest->faces();
}

Mesh ModelDecimation::mesh() const {
  const Impl& d = *impl_;
  if (d.halves[0]) return Collapser::joined_mesh(d.cage, *d.halves[0], *d.halves[1]);
  return d.rest->mesh();
}

std::vector<QueuedCollapse> ModelDecimation::next_collapses(int most) const {
  const Impl& d = *impl_;
  if (!d.halves[0]) return d.rest ? d.rest->peek(most) : std::vector<QueuedCollapse>{};
  // Both halves collapse at once: their queues, merged by cost.
  return cheapest_of(d.halves[0]->peek(most), d.halves[1]->peek(most), most);
}

ModelDecimateStats ModelDecimation::stats() const {
  const Impl& d = *impl_;
  if (!d.halves[0]) return d.rest->stats();
  ModelDecimateStats s = d.halves[0]->stats();
  add_stats(s, d.halves[1]->stats());
  return s;
}

namespace {

// Splits faces of `far` (farthest first), up to `most`, no two sharing a vertex nor a face the
// splits change: a face 1:3 at its farthest point, or, if that point is near an edge (where a
// third split would be a sliver), that edge at its midpoint. The new vertices are appended, and
// their new faces; returns, for each new vertex, the index in `far` of the face it split.
std::vector<int> split_far_faces(Mesh& cage, const std::vector<FarFace>& far, int most) {
  std::vector<char> used(cage.V.size(), 0);
  std::vector<int> sources;
  for (size_t i = 0; i < far.size() && static_cast<int>(sources.size()) < most; ++i) {
    const FarFace& f = far[i];
    const Tri t = cage.F[f.face];
    if (used[t[0]] || used[t[1]] || used[t[2]]) continue;
    const Vec3 &a = cage.V[t[0]], &b = cage.V[t[1]], &c = cage.V[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double n2 = n.squaredNorm();
    if (!(n2 > 0)) continue;
    std::array<double, 3> w;  // the farthest point's barycentric coordinates
    w[0] = (c - b).cross(f.at - b).dot(n) / n2;
    w[1] = (a - c).cross(f.at - c).dot(n) / n2;
    w[2] = 1 - w[0] - w[1];
    const int m = static_cast<int>(cage.V.size());
    const int k = static_cast<int>(std::min_element(w.begin(), w.end()) - w.begin());
    if (w[k] >= kFarFaceSplitFraction) {
      cage.V.push_back(w[0] * a + w[1] * b + w[2] * c);
      cage.F[f.face] = {t[0], t[1], m};
      cage.F.push_back({t[1], t[2], m});
      cage.F.push_back({t[2], t[0], m});
      used[t[0]] = used[t[1]] = used[t[2]] = 1;
    } else {
      // Edge (p, q) across from the smallest coordinate, and the face (q, p, s) beyond it.
      const int p = t[(k + 1) % 3], q = t[(k + 2) % 3], r = t[k];
      int g = -1, s = -1;
      for (size_t h = 0; h < cage.F.size() && g < 0; ++h) {
        for (int j = 0; j < 3; ++j) {
          if (cage.F[h][j] == q && cage.F[h][(j + 1) % 3] == p) {
            g = static_cast<int>(h);
            s = cage.F[h][(j + 2) % 3];
          }
        }
      }
      if (g < 0 || used[s]) continue;
      cage.V.push_back(0.5 * (cage.V[p] + cage.V[q]));
      cage.F[f.face] = {p, m, r};
      cage.F.push_back({m, q, r});
      cage.F[g] = {q, m, s};
      cage.F.push_back({m, p, s});
      used[p] = used[q] = used[r] = used[s] = 1;
    }
    used.push_back(1);
    sources.push_back(static_cast<int>(i));
  }
  return sources;
}

}  // namespace

Mesh lower_farthest(const Mesh& cage, const TriangleBvh& model, const LowerOptions& options,
                    const ModelDecimateOptions& collapses, double diagonal, LowerStats* stats) {
  LowerStats st;
  const double tolerance = kFarFaceTolerance * diagonal;
  Mesh best = cage;
  std::vector<FarFace> far = farthest_faces(best, model, options.fraction, tolerance);
  st.before = st.after = far.empty() ? 0 : far[0].distance / diagonal;
  if (options.rounds <= 0 || far.empty()) {
    if (stats) *stats = st;
    return best;
  }
  auto pieces = std::make_shared<const ModelPieces>(model.mesh());
  ModelDecimateOptions o = collapses;
  o.faces = static_cast<int>(cage.F.size());
  for (int round = 0; round < options.rounds; ++round) {
    // A split whose vertex cannot move down would leave its slivers: the round starts once more
    // without those.
    std::vector<FarFace> chosen = far;
    std::unique_ptr<Collapser> c;
    int splits = 0;
    for (int attempt = 0; attempt < 2; ++attempt) {
      Mesh split = best;
      const std::vector<int> sources = split_far_faces(split, chosen, options.faces_per_round);
      splits = static_cast<int>(sources.size());
      c.reset();
      if (splits == 0) break;
      const int first = static_cast<int>(best.V.size());
      std::vector<char> pinned(split.V.size(), 0);
      std::fill(pinned.begin() + first, pinned.end(), 1);
      c = std::make_unique<Collapser>(split, model, pieces, o, diagonal, false);
      c->pin(std::move(pinned));
      c->start();
      std::vector<FarFace> moved;
      for (int k = 0; k < splits; ++k) {
        if (c->position(first + k) != split.V[first + k]) moved.push_back(chosen[sources[k]]);
      }
      if (static_cast<int>(moved.size()) == splits) break;
      chosen = std::move(moved);
      c.reset();
    }
    if (!c) break;
    c->collapse_until(o.faces, std::numeric_limits<int>::max());
    // Back at the budget with placements bounded as the decimation's are, or not at all.
    if (c->faces() != o.faces || c->stats().unbounded) break;
    Mesh next = c->mesh();
    std::vector<FarFace> next_far = farthest_faces(next, model, options.fraction, tolerance);
    if (next_far.empty() || !(next_far[0].distance < far[0].distance - tolerance)) break;
    best = std::move(next);
    far = std::move(next_far);
    st.after = far[0].distance / diagonal;
    ++st.rounds;
    st.splits += splits;
  }
  if (stats) *stats = st;
  return best;
}

Mesh decimate_to_model(const Mesh& cage, const TriangleBvh& model,
                       const ModelDecimateOptions& options, double diagonal,
                       ModelDecimateStats* stats) {
  if (options.faces <= 0 || static_cast<int>(cage.F.size()) <= options.faces) {
    if (stats) *stats = {};
    return cage;
  }
  ModelDecimation d(cage, model, options, diagonal);
  while (d.step(1 << 20) > 0) {
  }
  if (stats) *stats = d.stats();
  return d.mesh();
}

}  // namespace autocage
