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
// (model_pieces.h), by a sum of solid angles over S's few triangles.
//
// Cost and placement. Every cage vertex starts with the quadric of one plane, tangent to the
// model's offset surface at the target distance where the line from the vertex to its nearest
// model point meets it, weighted by the vertex's area; a collapse adds its ends' quadrics. The new
// vertex goes to the quadric's minimum (directions the quadric barely constrains keep the edge's
// midpoint), moved back to within `reach` edge lengths of the midpoint. The cost is the quadric's
// error there plus what the quadrics cannot see, measured on the fan: its bulge, how much
// further from the model a face's centroid is than its corners (a face across a concavity).
// Edges are taken cheapest first.
//
// Fallbacks. A fan over a convex part comes too near the model where its vertex sits on the
// target: the placements are then lifted, the quadric's minimum with its planes moved out by a
// lift (the vertex follows the offset surface outward), the midpoint along the star's normal,
// lifts doubling from the one its ends needed (neighbours need about the same) up to `max_lift`
// clearances, the lowest passing one refined by bisection. Last comes the progressive hull's
// placement (decimate.h) near the edge: it contains the old cage, which keeps the model inside
// and no nearer than the cage was, so only the cage itself is tested. A placement dearer than the
// next edge in the queue sends its edge back at that price. An edge with no placement left waits
// until its star changes. If every edge waits above the budget, the lifts may reach half the edge
// and the progressive hull anywhere it reaches, so the budget is met wherever decimate_cage would
// meet it.
#include "core/decimate_to_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "core/collapse_placement.h"
#include "core/face_tree.h"
#include "core/geometry.h"
#include "core/model_pieces.h"
#include "core/stamp_marks.h"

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

}  // namespace

class ModelDecimation::Impl {
 public:
  Impl(const Mesh& cage, const TriangleBvh& model, const ModelDecimateOptions& options,
       double diagonal)
      : model_(&model),
        pieces_(model.mesh()),
        V_(cage.V),
        F_(cage.F),
        alive_(cage.F.size(), 1),
        vf_(vertex_faces(cage)),
        version_(cage.V.size(), 0),
        vertex_alive_(cage.V.size(), 1),
        lift_(cage.V.size(), 0.0),
        face_count_(static_cast<int>(cage.F.size())),
        options_(options),
        link_marks_(cage.V.size()),
        seen_marks_(cage.V.size()),
        fan_marks_(cage.F.size()),
        parked_at_(cage.V.size()) {
    origin_ = model.bounds().center();
    clearance_ = options.clearance * diagonal;
    target_ = (options.target > 0 ? options.target : 2 * options.clearance) * diagonal;
    scale_ = bounding_box(cage.V).diagonal();
    tan_min_angle_ = std::tan(std::clamp(options.min_angle_deg, 0.0, 89.0) * M_PI / 180.0);
    set_quadrics();
    rebuild_tree();
    for (const auto& e : unique_edges(Mesh{V_, F_})) {
      if (vertex_alive_[e[0]] && vertex_alive_[e[1]]) push(e[0], e[1]);
    }
  }

  bool done() const { return face_count_ <= options_.faces || (queue_.empty() && unbounded_); }
  int faces() const { return face_count_; }
  const ModelDecimateStats& stats() const { return stats_; }

  int step(int max_collapses) {
    int made = 0;
    while (made < max_collapses && !done()) {
      if (queue_.empty()) {
        // Every edge waits above the budget: the lifts and the progressive hull go further.
        unbounded_ = stats_.unbounded = true;
        requeue_all();
        continue;
      }
      const Entry e = queue_.top();
      queue_.pop();
      if (!vertex_alive_[e.u] || !vertex_alive_[e.v]) continue;
      if (version_[e.u] != e.version_u || version_[e.v] != e.version_v) continue;
      if (attempt(e)) {
        ++made;
        if (face_count_ <= tree_faces_ / 2) rebuild_tree();
      }
    }
    return made;
  }

  Mesh mesh() const {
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

 private:
  struct Entry {
    double cost;
    Vec3 w;       // the placement it was priced at
    double lift;  // and the distance its planes were moved out by
    int u, v;
    int version_u, version_v;
    bool repriced;  // sent back at the price of an allowed placement, w
    bool hull;      // w is the progressive hull's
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

  static bool has(const Tri& t, int x) { return t[0] == x || t[1] == x || t[2] == x; }

  double distance(const Vec3& p) const { return std::sqrt(model_->closest_point(p).distance_sq); }
  // The same, knowing that the model is at most `bound` away (the distance is 1-Lipschitz: a
  // point's bound is a nearby point's distance plus the way there), which lets the search drop
  // most of the model at once. A bound that rounding made shorter finds nothing: searched again.
  double distance(const Vec3& p, double bound) const {
    const double reach = bound * (1 + 1e-9);
    const TriangleBvh::Closest c = model_->closest_point(p, reach * reach);
    return c.face < 0 ? distance(p) : std::sqrt(c.distance_sq);
  }

  // Each vertex's quadric: the plane tangent to the offset surface at the target distance, on the
  // line from the vertex to its nearest model point, weighted by a third of its faces' area.
  void set_quadrics() {
    const int n = static_cast<int>(V_.size());
    Q_.assign(n, Quadric{});
    distance_.assign(n, 0.0);
    std::vector<double> area(n, 0.0);
    std::vector<Vec3> normal(n, Vec3::Zero());
    for (const Tri& t : F_) {
      const Vec3 c = (V_[t[1]] - V_[t[0]]).cross(V_[t[2]] - V_[t[0]]);
      for (int x : t) {
        area[x] += c.norm() / 6;
        normal[x] += c;
      }
    }
#pragma omp parallel for schedule(dynamic, 64)
    for (int x = 0; x < n; ++x) {
      if (vf_[x].empty()) continue;
      const TriangleBvh::Closest c = model_->closest_point(V_[x]);
      Vec3 dir = V_[x] - c.point;
      const double d = dir.norm();
      distance_[x] = d;
      if (c.face < 0 || !(d > 1e-9 * scale_)) {
        dir = normal[x];
        if (!(dir.norm() > 0)) continue;
      }
      dir.normalize();
      const Vec3 foot = c.face < 0 ? V_[x] : c.point;
      Q_[x] = Quadric::plane(dir, dir.dot(foot - origin_) + target_, area[x]);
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

  Quadric sum(int u, int v) const {
    Quadric q = Q_[u];
    q += Q_[v];
    return q;
  }

  // Where the quadric's minimum with its planes moved out by `lift` is, moved back to within
  // reach of the edge's midpoint.
  Vec3 within_reach(const Minimum& minimum, double lift, int u, int v) const {
    const Vec3 mid = 0.5 * (V_[u] + V_[v]) - origin_;
    Vec3 w = minimum.at(lift);
    const double reach = options_.reach * (V_[u] - V_[v]).norm();
    const double off = (w - mid).norm();
    if (off > reach) w = mid + (reach / off) * (w - mid);
    return w + origin_;
  }

  // The lift an edge's collapse starts from: half the larger of its ends'.
  double start_lift(int u, int v) const { return 0.5 * std::max(lift_[u], lift_[v]); }

  // Prices edge (u, v) at the quadric's minimum, lifted by start_lift(), and queues it.
  void push(int u, int v) {
    const Quadric q = sum(u, v);
    const double lift = start_lift(u, v);
    const Vec3 w = within_reach(Minimum(q, 0.5 * (V_[u] + V_[v]) - origin_), lift, u, v);
    queue_.push({q.error(w - origin_), w, lift, u, v, version_[u], version_[v], false, false});
  }

  // Every live edge back into the queue, none parked.
  void requeue_all() {
    for (Parked& p : parked_) p.done = true;
    for (auto& list : parked_at_) list.clear();
    for (const auto& e : unique_edges(Mesh{V_, F_})) {
      if (vertex_alive_[e[0]] && vertex_alive_[e[1]]) push(e[0], e[1]);
    }
  }

  // The faces around u or v, once each, into around_, and the two on edge (u, v) into shared_;
  // false if the edge is not on exactly two faces.
  bool gather(int u, int v) {
    around_.clear();
    int n_shared = 0;
    for (int f : vf_[u]) {
      around_.push_back(f);
      if (has(F_[f], v)) {
        if (n_shared == 2) return false;
        shared_[n_shared++] = f;
      }
    }
    if (n_shared != 2) return false;
    for (int f : vf_[v]) {
      if (!has(F_[f], u)) around_.push_back(f);
    }
    return true;
  }

  // The link condition: u and v have exactly the two opposite vertices as common neighbours.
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

  // The star's normal (its faces' vector area, unit; zero if it has none) into up_.
  void set_up() {
    up_ = Vec3::Zero();
    for (int f : around_) {
      const Tri& t = F_[f];
      up_ += (V_[t[1]] - V_[t[0]]).cross(V_[t[2]] - V_[t[0]]);
    }
    if (up_.norm() > 0) up_.normalize();
  }

  // The placements to try for the entry's edge, cheapest first, the progressive hull's last.
  void placements(const Entry& e) {
    const int u = e.u, v = e.v;
    quadric_ = sum(u, v);
    tries_.clear();
    minimum_ = Minimum(quadric_, 0.5 * (V_[u] + V_[v]) - origin_);
    const double edge = (V_[u] - V_[v]).norm();
    const double most = unbounded_ ? 0.5 * edge + 0.5 * clearance_ : options_.max_lift * clearance_;
    for (double lift = e.lift;; lift = std::max(2 * lift, 0.5 * clearance_)) {
      tries_.push_back(lift == e.lift && !e.repriced ? Placement{e.cost, e.w, e.lift, Base::Minimum}
                                                     : placement(Base::Minimum, lift, u, v));
      if (up_.norm() > 0) tries_.push_back(placement(Base::Middle, lift, u, v));
      if (lift > most) break;
    }
    std::stable_sort(tries_.begin(), tries_.end(),
                     [](const Placement& a, const Placement& b) { return a.cost < b.cost; });
    Vec3 w;
    if (hull_collapse_point(V_, F_, around_, shared_, u, v, scale_, &w) &&
        (unbounded_ || (w - 0.5 * (V_[u] + V_[v])).norm() <= kHullReach * edge)) {
      tries_.push_back({quadric_.error(w - origin_), w, 0.0, Base::Hull});
    }
  }

  // A placement of the edge being tried (placements() set quadric_ and minimum_, attempt() up_).
  Placement placement(Base base, double lift, int u, int v) const {
    const Vec3 w = base == Base::Minimum ? within_reach(minimum_, lift, u, v)
                                         : Vec3(0.5 * (V_[u] + V_[v]) + lift * up_);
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

  bool attempt(const Entry& e) {
    const int u = e.u, v = e.v;
    if (!gather(u, v) || !link_holds(u, v)) {
      ++stats_.refused_link;
      park(u, v);
      return false;
    }
    set_up();
    // A placement found allowed before is tried first, the others only if it is refused now.
    // (The progressive hull's depends on the whole star, which may have changed: found again.)
    Vec3 again = e.w;
    if (e.repriced &&
        (!e.hull || hull_collapse_point(V_, F_, around_, shared_, u, v, scale_, &again))) {
      ++stats_.attempts;
      const Refusal r = test(u, v, again, e.hull);
      if (r == Refusal::None) {
        lift_[u] = e.lift;
        commit(u, v, again, e.hull);
        return true;
      }
      count(r);
    }
    placements(e);
    hot_ = 0;
    // A fan too near the model at one lift is about as near at a lower one: those are skipped.
    double too_near = -1;
    for (Placement p : tries_) {
      if (!p.hull() && p.lift <= too_near) continue;
      ++stats_.attempts;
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
      if (!e.repriced) p.cost += fan_cost();
      // Dearer than the next edge: back into the queue at this price.
      if (!e.repriced && p.cost > e.cost * (1 + 1e-9) && !queue_.empty() &&
          queue_.top().cost < p.cost) {
        queue_.push({p.cost, p.w, p.lift, u, v, version_[u], version_[v], true, p.hull()});
        return false;
      }
      lift_[u] = p.lift;
      commit(u, v, p.w, p.hull());
      return true;
    }
    ++stats_.stuck;
    park(u, v);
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
  }

  // Tests collapsing (u, v) to w (around_, shared_ and up_ set); fills fan_ and, if allowed and
  // `measure`, its measures (measure_fan).
  Refusal test(int u, int v, const Vec3& w, bool hull, bool measure = true) {
    build_fan(u, v);
    const Vec3 old_u = V_[u];
    V_[u] = w;
    const Refusal r = test_fan(u, old_u, hull, measure);
    V_[u] = old_u;
    return r;
  }

  // No new face is a sliver or turns against its old one by a right angle, unless it still faces
  // the way the star does (a voxel staircase's riser turns that far when the fan smooths it). u
  // is at its new place, old_u where it was.
  bool fan_sound(int u, const Vec3& old_u) const {
    for (const auto& [f, t] : fan_) {
      const Tri& old = F_[f];
      const Vec3 n_new = (V_[t[1]] - V_[t[0]]).cross(V_[t[2]] - V_[t[0]]);
      const Vec3& a0 = old[0] == u ? old_u : V_[old[0]];
      const Vec3& a1 = old[1] == u ? old_u : V_[old[1]];
      const Vec3& a2 = old[2] == u ? old_u : V_[old[2]];
      const Vec3 n_old = (a1 - a0).cross(a2 - a0);
      if (n_new.dot(n_old) <= 0 && n_new.dot(up_) <= 0) return false;
      if (has_angle_below(V_[t[0]], V_[t[1]], V_[t[2]], tan_min_angle_)) return false;
    }
    return true;
  }

  // The fan's tests with u at its new place (old_u: where it was).
  Refusal test_fan(int u, const Vec3& old_u, bool hull, bool measure) {
    if (!fan_sound(u, old_u)) return Refusal::Shape;
    fan_boxes_.clear();
    Aabb fan_box;
    for (const auto& [f, t] : fan_) {
      fan_boxes_.push_back(triangle_box(V_[t[0]], V_[t[1]], V_[t[2]]));
      fan_box.extend(fan_boxes_.back());
    }
    for (size_t i = 0; i < fan_.size(); ++i) {
      for (size_t j = i + 1; j < fan_.size(); ++j) {
        if (overlap(fan_boxes_[i], fan_boxes_[j]) &&
            mesh_faces_conflict(V_, fan_[i].second, fan_[j].second)) {
          return Refusal::Crossing;
        }
      }
    }
    // Faces beyond the star have not moved, so the tree's boxes hold them.
    const bool crossing = tree_.any_of(fan_box, [&](int g) {
      if (fan_marks_.test(g)) return false;
      const Aabb& box = tree_.box(g);
      for (size_t i = 0; i < fan_.size(); ++i) {
        if (overlap(fan_boxes_[i], box) && mesh_faces_conflict(V_, fan_[i].second, F_[g])) {
          return true;
        }
      }
      return false;
    });
    if (crossing) return Refusal::Crossing;
    fan_u_distance_ = distance(V_[u], distance_[u] + (V_[u] - old_u).norm());
    if (!hull) {  // else the new cage contains the old one
      if (fan_u_distance_ <= clearance_) return Refusal::Clearance;
      // The face that came too near last is likeliest to again. A face whose corners are all
      // further from the model than the clearance plus the furthest any of its points is from
      // its nearest corner (at most its longest edge / sqrt 3) is clear without a search.
      const int n = static_cast<int>(fan_.size());
      for (int i = 0; i < n; ++i) {
        const int k = (hot_ + i) % n;
        const Tri& t = fan_[k].second;
        double nearest = std::numeric_limits<double>::infinity(), longest = 0;
        for (int j = 0; j < 3; ++j) {
          nearest = std::min(nearest, t[j] == u ? fan_u_distance_ : distance_[t[j]]);
          longest = std::max(longest, (V_[t[j]] - V_[t[(j + 1) % 3]]).squaredNorm());
        }
        if (nearest - std::sqrt(longest / 3) > clearance_ * (1 + 1e-9)) continue;
        if (model_->triangle_within(V_[t[0]], V_[t[1]], V_[t[2]], clearance_)) {
          hot_ = k;
          return Refusal::Clearance;
        }
      }
      if (swept(u, old_u)) return Refusal::Swept;
    }
    if (measure) measure_fan(u);
    return Refusal::None;
  }

  // Would a piece of the model change sides (see the top)? The old star has u at old_u.
  bool swept(int u, const Vec3& old_u) const {
    Aabb box;
    for (int f : around_) {
      for (int x : F_[f]) box.extend(x == u ? old_u : V_[x]);
    }
    box.extend(V_[u]);
    const Mesh& model = model_->mesh();
    auto at = [&](int x) -> const Vec3& { return x == u ? old_u : V_[x]; };
    return !pieces_.for_each_inside(box, [&](int vertex) {
      const Vec3& p = model.V[vertex];
      double sum = 0;
      for (int f : around_) {
        const Tri& t = F_[f];
        sum += solid_angle(p, at(t[0]), at(t[1]), at(t[2]));
      }
      for (const auto& [f, t] : fan_) sum -= solid_angle(p, V_[t[0]], V_[t[1]], V_[t[2]]);
      return std::abs(sum) < 2 * M_PI;  // winding number 0, not +-1
    });
  }

  // The fan's bulge with u at its new place: how much further from the model than its corners'
  // mean distance a face's centroid is (into bulge_).
  void measure_fan(int u) {
    const double du = fan_u_distance_;  // test_fan() measured it
    bulge_ = 0;
    for (const auto& [f, t] : fan_) {
      double corners = 0;
      for (int x : t) corners += x == u ? du : distance_[x];
      const Vec3 centroid = (V_[t[0]] + V_[t[1]] + V_[t[2]]) / 3;
      const int x = t[0] == u ? t[1] : t[0];
      const double dc = distance(centroid, std::min(du + (centroid - V_[u]).norm(),
                                                    distance_[x] + (centroid - V_[x]).norm()));
      bulge_ = std::max(bulge_, dc - corners / 3);
    }
  }

  // What the quadrics do not see, from measure_fan(): the bulge, weighted like the quadric.
  double fan_cost() const { return options_.bulge * quadric_.weight * bulge_ * bulge_; }

  // Applies the collapse test() allowed, and queues the edges it changed.
  void commit(int u, int v, const Vec3& w, bool hull) {
    apply(u, v, w);
    distance_[u] = fan_u_distance_;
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
    V_[u] = w;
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
    }
    vf_[u].insert(vf_[u].end(), vf_[v].begin(), vf_[v].end());
    vf_[v].clear();
    vertex_alive_[v] = 0;
    Q_[u] += Q_[v];
    ++version_[u];
    ring_.clear();
    seen_marks_.clear();
    seen_marks_.set(u);
    for (int f : vf_[u]) {
      for (int x : F_[f]) {
        if (!seen_marks_.test_and_set(x)) ring_.push_back(x);
      }
    }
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
      if (!vertex_alive_[p.u] || !vertex_alive_[p.v] || p.u == priced || p.v == priced) continue;
      push(p.u, p.v);
    }
    unparking_.clear();
  }

  const TriangleBvh* model_;
  ModelPieces pieces_;
  // The cage being collapsed: faces keep their index, dead ones are flagged.
  std::vector<Vec3> V_;
  std::vector<Tri> F_;
  std::vector<char> alive_;
  std::vector<std::vector<int>> vf_;  // live faces around each vertex
  std::vector<int> version_;          // by vertex: bumped when it moves or its quadric changes
  std::vector<char> vertex_alive_;
  std::vector<Quadric> Q_;
  std::vector<double> lift_;      // by vertex: the lift its placement needed (0: an original)
  std::vector<double> distance_;  // by vertex: its distance from the model
  int face_count_ = 0;

  ModelDecimateOptions options_;
  Vec3 origin_ = Vec3::Zero();  // the quadrics' (the model's box centre: no rounding far out)
  double clearance_ = 0, target_ = 0, scale_ = 1, tan_min_angle_ = 0;
  bool unbounded_ = false;  // every edge waited above the budget once
  std::priority_queue<Entry> queue_;
  ModelDecimateStats stats_;
  FaceTree tree_;
  int tree_faces_ = 0;  // live faces when the tree was built

  // The edge being tried, reused by every attempt.
  std::vector<int> around_;
  int shared_[2] = {-1, -1};
  Vec3 up_ = Vec3::Zero();
  Quadric quadric_;
  Minimum minimum_;
  std::vector<Placement> tries_;
  std::vector<std::pair<int, Tri>> fan_;
  std::vector<Aabb> fan_boxes_;
  int hot_ = 0;  // the fan face that came too near the model last
  double fan_u_distance_ = 0, bulge_ = 0;
  std::vector<int> ring_, unparking_;
  Marks link_marks_, seen_marks_, fan_marks_;

  struct Parked {
    int u, v;
    bool done;  // queued again
  };
  std::vector<Parked> parked_;
  std::vector<std::vector<int>> parked_at_;  // by vertex, indices into parked_
};

ModelDecimation::ModelDecimation(const Mesh& cage, const TriangleBvh& model,
                                 const ModelDecimateOptions& options, double diagonal)
    : impl_(std::make_unique<Impl>(cage, model, options, diagonal)) {}
ModelDecimation::~ModelDecimation() = default;
ModelDecimation::ModelDecimation(ModelDecimation&&) noexcept = default;
ModelDecimation& ModelDecimation::operator=(ModelDecimation&&) noexcept = default;

int ModelDecimation::step(int max_collapses) { return impl_->step(max_collapses); }
bool ModelDecimation::done() const { return impl_->done(); }
int ModelDecimation::faces() const { return impl_->faces(); }
Mesh ModelDecimation::mesh() const { return impl_->mesh(); }
const ModelDecimateStats& ModelDecimation::stats() const { return impl_->stats(); }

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
