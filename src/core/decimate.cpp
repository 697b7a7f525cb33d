// Cage decimation by containment-preserving edge collapses (progressive hulls, Sander et al.
// 2000). Collapsing edge (u, v) to a new point w replaces the faces around u and v by a fan
// around w. If w lies on the outer side of the plane of every replaced face, the new fan encloses
// the old surface, so whatever was inside stays inside and keeps at least its distance to the
// cage. The w that adds the least volume is a small linear program (collapse_placement.h).
//
// The new vertex may be kept to a convex region as well (DecimateOptions::bound: its planes join
// the program where its answer leaves the region), so that no vertex goes far out along a thin
// wedge of planes; if every edge then waits above the budget, the whole cage's decimator drops
// the region (the halves below keep it: the decimator of the joined cage decides).
//
// Edges are taken cheapest first from a priority queue. Every edge holds one live token: a queued
// entry, priced with its vertices' version numbers, or a parked record (the edge could not
// collapse: no feasible w, or refused). A collapse bumps the versions of the new vertex and its
// ring. The edges at the new vertex are priced at once; the ring's other edges, whose cost moves
// less, are priced again only when their stale entry comes up (an edge touched by many
// collapses is priced once), and parked edges there are queued again.
//
// Dense input (tens of thousands of faces, large exactly coplanar regions) is kept fast by:
// - a box hierarchy over the live cage faces for the self-intersection test (face_tree.h), rebuilt
//   whenever half of the faces it was built on have gone; one query per collapse;
// - a flat fast path: when every face around the edge lies in one axis-aligned plane (exactly, as
//   on a voxel shell), w is the edge's midpoint at zero cost without the linear program and, if
//   no new triangle flips, the new fan covers exactly the old faces, so no face of the cage can
//   meet it and the crossing test is skipped (see collapse()); so is it for a collapse onto one
//   end whose other end's faces lie in one such plane (a crease vertex taking a flat neighbour);
// - an edge proven stuck (two faces of its star facing apart) stays parked, unpriced, until one
//   of those faces changes;
// - the linear program's fast search (solve_collapse_placement());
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

#include "core/cage_halves.h"
#include "core/collapse_mesh.h"
#include "core/collapse_placement.h"
#include "core/edge_table.h"
#include "core/geometry.h"

namespace autocage {

namespace {

// Cages with this many edges or more have their edges first priced in threads.
constexpr long kParallelPricing = 1024;

class Decimator {
 public:
  Decimator(const Mesh& cage, const DecimateOptions& options)
      : cage_(cage),
        version_(cage.V.size(), 0),
        options_(options),
        parked_at_(cage.V.size()),
        face_version_(cage.F.size(), 0),
        priced_all_at_(cage.V.size(), -1) {
    scale_ = bounding_box(cage.V).diagonal();
    bounded_ = !options_.bound.empty();
    tan_min_angle_ = std::tan(std::clamp(options_.min_angle_deg, 0.0, 89.0) * M_PI / 180.0);
    face_plane_.resize(cage_.F.size());
    has_plane_.resize(cage_.F.size());
    for (size_t f = 0; f < cage_.F.size(); ++f) set_face_plane(static_cast<int>(f));
    cage_.rebuild_tree();
  }

  // Collapses may only move and join vertices strictly inside `region` (see decimate_cage).
  void restrict_to(const Region& region) { region_ = region; }

  // Prices every edge of the untouched cage, once, before the first collapse: in threads (when
  // not already in a parallel region), queued in order.
  void start() {
    started_ = true;
    const std::vector<std::array<int, 2>> edges =
        edge_table(cage_.F, static_cast<int>(cage_.V.size())).edges;
    std::vector<Entry> storage;
    storage.reserve(4 * edges.size());
    queue_ = std::priority_queue<Entry>(std::less<Entry>(), std::move(storage));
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

  // Every live edge priced anew into the queue, none parked.
  void requeue_all() {
    queue_ = {};
    parked_.clear();
    for (auto& list : parked_at_) list.clear();
    cage_.for_each_edge([&](int a, int b) { push(a, b); });
  }

  // Collapses cheapest first until at most `stop` faces are left, nothing can collapse, or
  // `most` collapses are made; returns how many it made. The queue and the parked edges carry
  // over from one call to the next, so the collapses do not depend on how they are split into
  // calls.
  int collapse_until(int stop, int most) {
    StepCollapses step(most);
    return collapse_until(stop, step);
  }
  // The same, each collapse taken from `step`, which the other half may share.
  int collapse_until(int stop, StepCollapses& step) {
    if (!started_) start();
    int made = 0;
    while (cage_.face_count > stop) {
      if (queue_.empty()) {
        // Every edge waits above the budget: the whole cage's decimator drops the bound and
        // prices every edge anew (a half's leaves that to the decimator of the joined cage).
        if (!bounded_ || region_.axis >= 0) break;
        bounded_ = false;
        requeue_all();
        continue;
      }
      const Entry e = queue_.top();
      if (!cage_.vertex_alive[e.u] || !cage_.vertex_alive[e.v]) {  // the edge is gone
        queue_.pop();
        continue;
      }
      if (version_[e.u] != e.version_u || version_[e.v] != e.version_v) {
        // Its neighbourhood changed since it was priced: price it again, put it back, unless a
        // newer entry replaced it when all edges at one of its ends were priced.
        queue_.pop();
        if (e.epoch >= priced_all_at_[e.u] && e.epoch >= priced_all_at_[e.v]) push(e.u, e.v);
        continue;
      }
      if (!step.take()) break;
      queue_.pop();
      if (!collapse(e.u, e.v, e.w, e.flat)) {
        ++stats_.refused;
        park(e.u, e.v);
        step.give_back();
        continue;
      }
      ++made;
      ++stats_.collapses;
      stats_.added_volume += e.cost;
      if (cage_.face_count <= cage_.tree_faces / 2) cage_.rebuild_tree();
    }
    return made;
  }

  // The next `most` entries the queue would offer (see CageDecimation::next_collapses), from a
  // copy of it: stale entries priced again there as collapse_until would.
  std::vector<QueuedCollapse> peek(int most) const {
    std::vector<QueuedCollapse> out;
    if (!started_) return out;
    std::priority_queue<Entry> queue = queue_;
    Scratch scratch;
    while (static_cast<int>(out.size()) < most && !queue.empty()) {
      const Entry e = queue.top();
      queue.pop();
      if (!cage_.vertex_alive[e.u] || !cage_.vertex_alive[e.v]) continue;
      if (version_[e.u] != e.version_u || version_[e.v] != e.version_v) {
        if (e.epoch >= priced_all_at_[e.u] && e.epoch >= priced_all_at_[e.v]) {
          const Pricing p = price(e.u, e.v, scratch);
          if (p.queue) queue.push(p.entry);
        }
        continue;
      }
      out.push_back({cage_.V[e.u], cage_.V[e.v], e.w, e.cost});
    }
    return out;
  }

  // What collapsing edge (u, v) would do now, priced as the queue prices it.
  std::optional<QueuedCollapse> price_edge(int u, int v) const {
    Scratch scratch;
    const Pricing p = price(u, v, scratch);
    if (!p.queue) return std::nullopt;
    return QueuedCollapse{cage_.V[u], cage_.V[v], p.entry.w, p.entry.cost};
  }

  // No collapse is left to make toward `stop` faces (the whole cage's decimator first drops its
  // bound).
  bool finished(int stop) const {
    return started_ && (cage_.face_count <= stop ||
                        (queue_.empty() && (!bounded_ || region_.axis >= 0)));
  }
  int face_count() const { return cage_.face_count; }
  const DecimateStats& stats() const { return stats_; }
  Mesh mesh() const { return cage_.compact(); }

  // The cage that decimators `below` and `above`, run on copies of `cage` restricted to the two
  // sides of a plane, leave together: each side's vertices and faces as its decimator left them.
  // A face one side changed had all its vertices inside that side's region, so the other side
  // left it as it was.
  static Mesh join(const Mesh& cage, const Decimator& below, const Decimator& above) {
    return CollapseMesh::joined(cage, below.cage_, above.cage_, above.region_);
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

  // The plane of face f (unit outward normal), kept for pricing; none for a degenerate face.
  void set_face_plane(int f) {
    const Tri& t = cage_.F[f];
    const Vec3 &a = cage_.V[t[0]], &b = cage_.V[t[1]], &c = cage_.V[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    has_plane_[f] = len > 0;
    if (len > 0) {
      const Vec3 unit = n / len;
      face_plane_[f] = {unit, unit.dot(a)};
    }
  }

  // Do `faces` all lie in one axis-aligned plane through p, all facing the same way? Exact
  // coordinate equality: a midpoint of two of their vertices lies exactly in the plane too.
  bool in_one_plane(const std::vector<int>& faces, const Vec3& p) const {
    for (int k = 0; k < 3; ++k) {
      int sign = 0;
      bool flat = true;
      for (int f : faces) {
        const Tri& t = cage_.F[f];
        const Vec3 &a = cage_.V[t[0]], &b = cage_.V[t[1]], &c = cage_.V[t[2]];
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
      if (!price || !cage_.vertex_alive[p.u] || !cage_.vertex_alive[p.v]) continue;
      if (p.proof_f >= 0 && cage_.alive[p.proof_f] && cage_.alive[p.proof_g] &&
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
    std::vector<PlacementPlane> planes;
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
    if (!region_.holds(cage_.V[u]) || !region_.holds(cage_.V[v])) return out;
    if (!cage_.gather(u, v, s.around, s.shared)) return out;
    const Vec3 mid = 0.5 * (cage_.V[u] + cage_.V[v]);
    if (in_one_plane(s.around, cage_.V[u])) {
      // The linear program's answer on a single plane: the volume is the same everywhere on it
      // (zero added), and ties go to the midpoint.
      return queue(0.0, mid, true);
    }
    std::vector<PlacementPlane>& planes = s.planes;
    std::vector<int>& plane_faces = s.plane_faces;
    Vec3 g;  // gradient of the volume in w
    double old_volume_part;
    collapse_program(
        cage_.V, cage_.F, s.around, s.shared, u, v, mid, scale_,
        [&](int f) { return has_plane_[f] ? &face_plane_[f] : nullptr; }, planes, plane_faces, g,
        old_volume_part);
    const double edge = (cage_.V[u] - cage_.V[v]).norm();
    const double scale = std::max(edge, 1e-12 * scale_);
    // Two planes facing apart leave nothing outside both: with n_j ~ -n_i, n_i . w >= d_i and
    // n_j . w >= d_j need d_i - n_i . mid <= -(d_j - n_j . mid) up to the placement's tolerance
    // and the normals' mismatch over its reach (4 edge lengths). The proof spares the program,
    // and keeps the edge parked while both faces stay as they are.
    for (size_t i = 0; i < planes.size(); ++i) {
      for (size_t j = i + 1; j < planes.size(); ++j) {
        const PlacementPlane &a = planes[i], &b = planes[j];
        if (a.n.dot(b.n) > -0.5) continue;
        const double gap = (a.d - a.n.dot(mid)) + (b.d - b.n.dot(mid));
        if (gap > 2e-9 * scale + 4 * scale * (a.n + b.n).norm() + 1e-6 * scale) {
          return park_with(plane_faces[i], plane_faces[j]);
        }
      }
    }
    const Vec3 fallbacks[3] = {cage_.V[u], cage_.V[v], mid};
    CollapsePlacement c = solve_collapse_placement(planes, g, mid, scale, fallbacks, s.tight);
    // An answer beyond the bound takes the bound's planes it crosses into the program, until the
    // answer keeps to the bound or nothing does. The answer then keeps to the star's planes and
    // all of the bound's, though a corner made by a bound plane left out could cost less.
    while (c.feasible && bounded_) {
      const size_t before = planes.size();
      for (const PlacementPlane& b : options_.bound) {
        if (b.n.dot(c.w) < b.d - 1e-9 * scale) {
          planes.push_back(b);
          plane_faces.push_back(-1);
        }
      }
      if (planes.size() == before) break;
      c = solve_collapse_placement(planes, g, mid, scale, fallbacks, s.tight);
    }
    if (!c.feasible) return out;
    const double added = g.dot(c.w - mid) - old_volume_part;
    // A half-edge collapse (w at one end) whose other end's faces lie in one axis-aligned plane
    // leaves the surface as it was, as a flat star does (see collapse()): the other end's disk is
    // refanned from a point of its boundary.
    const bool at_u = c.w == cage_.V[u], at_v = c.w == cage_.V[v];
    const bool flat = (at_u && in_one_plane(cage_.vf[v], cage_.V[v])) ||
                      (at_v && in_one_plane(cage_.vf[u], cage_.V[u]));
    return queue(std::max(0.0, added), c.w, flat);
  }

  bool collapse(int u, int v, const Vec3& w, bool flat) {
    // The link condition decides here only: the edge is tried again when its neighbourhood
    // changes.
    if (!cage_.gather(u, v, around_, shared_) || !cage_.link_holds(u, v)) return false;
    if (!region_.holds(w)) return false;
    for (int f : around_) {
      for (int x : cage_.F[f]) {
        if (!region_.holds(cage_.V[x])) return false;
      }
    }
    // The new fan, with u at w.
    cage_.build_fan(u, v, around_, shared_, fan_);
    const Vec3 old_u = cage_.V[u];
    cage_.V[u] = w;
    auto refuse = [&](int& reason) {
      cage_.V[u] = old_u;
      ++reason;
      return false;
    };
    for (const auto& [f, t] : fan_) {
      const Tri& old = cage_.F[f];
      const Vec3 n_new = (cage_.V[t[1]] - cage_.V[t[0]]).cross(cage_.V[t[2]] - cage_.V[t[0]]);
      const Vec3& a0 = old[0] == u ? old_u : cage_.V[old[0]];
      const Vec3& a1 = old[1] == u ? old_u : cage_.V[old[1]];
      const Vec3& a2 = old[2] == u ? old_u : cage_.V[old[2]];
      const Vec3 n_old = (a1 - a0).cross(a2 - a0);
      if (n_new.dot(n_old) <= 0) return refuse(stats_.refused_shape);
      if (has_angle_below(cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]], tan_min_angle_)) {
        return refuse(stats_.refused_shape);
      }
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
        fan_boxes_.push_back(triangle_box(cage_.V[t[0]], cage_.V[t[1]], cage_.V[t[2]]));
        fan_box.extend(fan_boxes_.back());
      }
      for (size_t i = 0; i < fan_.size(); ++i) {
        for (size_t j = i + 1; j < fan_.size(); ++j) {
          if (overlap(fan_boxes_[i], fan_boxes_[j]) &&
              mesh_faces_conflict(cage_.V, fan_[i].second, fan_[j].second)) {
            return refuse(stats_.refused_crossing);
          }
        }
      }
      // Faces beyond the star have not moved, so the tree's boxes hold them; one query for the
      // whole fan, then each fan face against what its own box meets.
      const bool crossing = cage_.tree.any_of(fan_box, [&](int g) {
        if (cage_.in_star(g)) return false;
        const Aabb& box = cage_.tree.box(g);
        for (size_t i = 0; i < fan_.size(); ++i) {
          if (overlap(fan_boxes_[i], box) &&
              mesh_faces_conflict(cage_.V, fan_[i].second, cage_.F[g])) {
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
    cage_.apply(u, v, shared_, fan_);
    for (const auto& [f, t] : fan_) {
      ++face_version_[f];
      set_face_plane(f);
    }
    cage_.ring(u, ring_);
    ++version_[u];
    for (int x : ring_) ++version_[x];
    // The edges at u change most: price them all now (their older entries are superseded, their
    // parked records dropped). The ring's other edges wait until they come up.
    ++epoch_;
    priced_all_at_[u] = epoch_;
    unpark(u, false);
    for (int x : ring_) unpark(x, true);
    for (int x : ring_) push(u, x);
  }

  CollapseMesh cage_;         // the cage being collapsed
  std::vector<int> version_;  // bumped whenever a vertex's star changes

  DecimateOptions options_;
  Region region_;
  double scale_ = 1;
  double tan_min_angle_ = 0;
  bool started_ = false;
  std::priority_queue<Entry> queue_;
  DecimateStats stats_;

  // Scratch, reused by every push and collapse.
  std::vector<int> around_;
  int shared_[2] = {-1, -1};
  Scratch scratch_;
  std::vector<FanFace> fan_;
  std::vector<Aabb> fan_boxes_;
  std::vector<int> ring_, unparking_;  // the ring around u but u; parked records being queued

  struct Parked {
    int u, v;
    bool done;             // queued again
    int proof_f, proof_g;  // faces that prove the edge cannot collapse, or -1
    int version_f, version_g;
  };
  std::vector<Parked> parked_;
  std::vector<std::vector<int>> parked_at_;  // by vertex, indices into parked_
  std::vector<int> face_version_;            // by face: bumped whenever the face changes
  std::vector<PlacementPlane> face_plane_;  // by face, valid where has_plane_
  std::vector<char> has_plane_;
  bool bounded_ = false;            // new vertices keep to options_.bound
  int epoch_ = 0;                   // collapses made
  std::vector<int> priced_all_at_;  // by vertex: epoch when all its edges were last priced
};

void add_stats(DecimateStats& to, const DecimateStats& from) {
  to.collapses += from.collapses;
  to.refused += from.refused;
  to.refused_shape += from.refused_shape;
  to.refused_crossing += from.refused_crossing;
  to.added_volume += from.added_volume;
}

}  // namespace

// A cage of kSplitFaces or more is decimated in two halves at once, then the rest. The vertices
// below and above the median plane across the longest side are decimated apart, each half by its
// own decimator on its own copy of the cage, which changes only faces whose vertices all lie on
// its side of a band around the plane: the faces either half changes are that far from all the
// faces the other changed, so neither can meet the other's, and each was tested against the rest
// of the cage as it stays. Each half removes most of its share of the faces to remove (by its
// share of the faces); the collapses left, across the band among them, are made by one decimator
// on the joined cage. The result does not depend on the threads.
struct CageDecimation::Impl {
  Mesh cage;  // the input
  DecimateOptions options;
  std::unique_ptr<Decimator> halves[2];   // while the halves are decimated
  std::array<int, 2> half_stop = {0, 0};  // the face count each half stops at
  DecimateStats half_stats;               // both halves', once they are joined
  std::unique_ptr<Decimator> rest;        // the whole cage, after the halves if there were any
};

CageDecimation::CageDecimation(const Mesh& cage, const DecimateOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.cage = cage;
  d.options = options;
  const int n = static_cast<int>(cage.F.size());
  if (options.faces <= 0 || n <= options.faces) return;  // nothing to do
  if (n < kSplitFaces) {
    d.rest = std::make_unique<Decimator>(d.cage, options);
    return;
  }
  const CageHalves h = split_in_halves(cage, kSplitBand);
  d.half_stop = half_stops(h, n, options.faces);
#pragma omp parallel for schedule(static, 1)
  for (int side = 0; side < 2; ++side) {
    d.halves[side] = std::make_unique<Decimator>(d.cage, options);
    d.halves[side]->restrict_to(h.region[side]);
  }
}

CageDecimation::~CageDecimation() = default;
CageDecimation::CageDecimation(CageDecimation&&) noexcept = default;
CageDecimation& CageDecimation::operator=(CageDecimation&&) noexcept = default;

int CageDecimation::step(int most) {
  Impl& d = *impl_;
  if (done() || most <= 0) return 0;
  int made = 0;
  if (d.halves[0]) {
    // The collapses asked for are shared between the halves that have any left (a half's first
    // call prices its edges, on the one thread it has here); once neither has, the joined cage
    // makes the rest of them.
    auto open = [&](int side) { return !d.halves[side]->finished(d.half_stop[side]); };
    made = collapse_in_halves(most, open, [&](int side, StepCollapses& step) {
      return d.halves[side]->collapse_until(d.half_stop[side], step);
    });
    if (open(0) || open(1)) return made;
    const Mesh joined = Decimator::join(d.cage, *d.halves[0], *d.halves[1]);
    for (auto& half : d.halves) {
      add_stats(d.half_stats, half->stats());
      half.reset();
    }
    d.rest = std::make_unique<Decimator>(joined, d.options);
    if (made == most) return made;
  }
  return made + d.rest->collapse_until(d.options.faces, most - made);
}

bool CageDecimation::done() const {
  const Impl& d = *impl_;
  return !d.halves[0] && (!d.rest || d.rest->finished(d.options.faces));
}

int CageDecimation::faces() const {
  const Impl& d = *impl_;
  if (d.halves[0]) {
    const int n = static_cast<int>(d.cage.F.size());
    return n - 2 * (d.halves[0]->stats().collapses + d.halves[1]->stats().collapses);
  }
  return d.rest ? d.rest->face_count() : static_cast<int>(d.cage.F.size());
}

Mesh CageDecimation::mesh() const {
  const Impl& d = *impl_;
  if (d.halves[0]) return Decimator::join(d.cage, *d.halves[0], *d.halves[1]);
  return d.rest ? d.rest->mesh() : d.cage;
}

DecimateStats CageDecimation::stats() const {
  const Impl& d = *impl_;
  DecimateStats s = d.half_stats;
  for (const auto& half : d.halves) {
    if (half) add_stats(s, half->stats());
  }
  if (d.rest) add_stats(s, d.rest->stats());
  return s;
}

std::vector<QueuedCollapse> cheapest_of(std::vector<QueuedCollapse> a,
                                        const std::vector<QueuedCollapse>& b, int most) {
  a.insert(a.end(), b.begin(), b.end());
  std::stable_sort(a.begin(), a.end(), [](const QueuedCollapse& x, const QueuedCollapse& y) {
    return x.cost < y.cost;
  });
  if (static_cast<int>(a.size()) > most) a.resize(most);
  return a;
}

std::vector<QueuedCollapse> CageDecimation::next_collapses(int most) const {
  const Impl& d = *impl_;
  if (!d.halves[0]) return d.rest ? d.rest->peek(most) : std::vector<QueuedCollapse>{};
  // Both halves collapse at once: their queues, merged by cost.
  return cheapest_of(d.halves[0]->peek(most), d.halves[1]->peek(most), most);
}

std::optional<QueuedCollapse> price_collapse(const Mesh& cage, const DecimateOptions& options,
                                             int u, int v) {
  const int n = static_cast<int>(cage.V.size());
  if (u < 0 || v < 0 || u >= n || v >= n || u == v) return std::nullopt;
  return Decimator(cage, options).price_edge(u, v);
}

std::vector<PlacementPlane> containing_planes(const Mesh& hull, const Mesh& cage, double margin) {
  const double scale = bounding_box(hull.V).diagonal();
  std::vector<PlacementPlane> planes;
  planes.reserve(hull.F.size());
  for (const Tri& t : hull.F) {
    const Vec3& a = hull.V[t[0]];
    const Vec3 n = (hull.V[t[1]] - a).cross(hull.V[t[2]] - a);
    if (!(n.norm() > 0)) continue;
    const Vec3 unit = n / n.norm();
    double offset = unit.dot(a) + margin;
    for (const Vec3& x : cage.V) offset = std::max(offset, unit.dot(x));
    // A flat facet split into triangles gives one plane (kept once, as the placement program
    // keeps the star's): fewer planes near an answer keep its search short.
    const PlacementPlane inward{-unit, -offset};
    if (std::none_of(planes.begin(), planes.end(),
                     [&](const PlacementPlane& p) { return same_plane(p, inward, scale); })) {
      planes.push_back(inward);
    }
  }
  return planes;
}

Mesh decimate_cage(const Mesh& cage, const DecimateOptions& options, DecimateStats* stats) {
  CageDecimation decimation(cage, options);
  while (!decimation.done()) decimation.step(std::numeric_limits<int>::max());
  if (stats) *stats = decimation.stats();
  return decimation.mesh();
}

}  // namespace autocage
