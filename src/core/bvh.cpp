// Bounding volume hierarchy over triangles. Built top-down by splitting the centroids at the
// median of their widest axis (binned, then nth_element within the median's bin: O(n log n),
// balanced, depth ~log2(n / leaf)); nodes are stored depth-first so a traversal walks memory
// mostly forwards, and the leaves' triangles in leaf order, over a copy of the vertices in the
// order the leaves first use them, so that a leaf reads nearby memory instead of chasing the
// mesh's indices across it (a triangle's box is made from its corners when needed, which costs
// less than reading a stored one). Queries use an explicit stack and prune with box distances
// before any exact triangle test.
#include "core/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/geometry.h"

namespace autocage {

namespace {

// point_box_distance_sq of geometry.h, the same arithmetic, inlined in the traversal loops that
// call it millions of times (box_gap_sq, its box to box sibling, is TriangleBvh's).
inline double point_gap_sq(const Vec3& p, const Aabb& b) {
  const Vec3 gap = (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0);
  return gap.squaredNorm();
}

// Slab test: does the ray origin + t * dir, 0 <= t <= t_max, meet the box? inv = 1 / dir
// componentwise. *enter (if given): the least such t in the box.
bool ray_meets_box(const Vec3& origin, const Vec3& inv, const Aabb& box,
                   double t_max = std::numeric_limits<double>::infinity(),
                   double* enter = nullptr) {
  double t0 = 0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double a = (box.min[k] - origin[k]) * inv[k];
    double b = (box.max[k] - origin[k]) * inv[k];
    if (std::isnan(a) || std::isnan(b)) {
      // dir[k] == 0: inside the slab or not at all.
      if (origin[k] < box.min[k] || origin[k] > box.max[k]) return false;
      continue;
    }
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  if (enter) *enter = t0;
  return true;
}

// Moller-Trumbore; counts hits with t > 0 (the origin itself is not a hit).
bool ray_hits_triangle(const Vec3& origin, const Vec3& dir, const Vec3& a, const Vec3& b,
                       const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const Vec3 s = origin - a;
  const double u = s.dot(h) * inv;
  if (u < 0 || u > 1) return false;
  const Vec3 q = s.cross(e1);
  const double v = dir.dot(q) * inv;
  if (v < 0 || u + v > 1) return false;
  return e2.dot(q) * inv > 0;
}

// The exact test of query triangle (a, b, c) against one mesh triangle: within r, or for r = 0,
// meeting. The searches and face_within make it alike, so they find the same triangles.
bool pair_within(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p0, const Vec3& p1,
                 const Vec3& p2, double r) {
  return r > 0 ? triangles_within(a, b, c, p0, p1, p2, r)
               : triangles_intersect(a, b, c, p0, p1, p2);
}

// Models from this many triangles up are built in threads (below it the threads cost more than
// they save; bench/README.md).
constexpr int kParallelBuild = 1 << 14;

// Ranges from this many triangles up are split by binning (split_items), into this many bins.
constexpr int kBinnedSplit = 1 << 6;
constexpr int kSplitBins = 1024;

// Nodes of more triangles than this get no slab: that high up the triangles face every way, and a
// slab costs a pass over its node's corners (each triangle is passed over at most ~7 times).
constexpr int kMostSlabTriangles = 1 << 9;
// A node gets a slab when its triangles roughly agree on a direction: the length of their normals'
// sum (area-weighted) is at least this fraction of their total area (about: no normal more than
// 60 degrees from the mean).
constexpr double kSlabAgreement = 0.5;
// The axis is a unit vector rounded to floats, so its length is within 1e-6 of 1: distances
// measured along it are divided by that much more.
constexpr double kAxisLength = 1 + 1e-6;

// Median splits end in leaves of leaf_size / 2 to leaf_size triangles: fewer than 4n / leaf_size
// nodes (+1 for the root).
size_t most_nodes(int triangles, int leaf_size) { return 4 * (triangles / leaf_size) + 3; }

}  // namespace

TriangleBvh::TriangleBvh(const Mesh& mesh, int leaf_size, bool slabs)
    : mesh_(&mesh), slabs_(slabs) {
  const int n = static_cast<int>(mesh.F.size());
  if (n == 0) return;
  // The build reorders centroids with their triangle's index side by side, so that splitting a
  // range reads consecutive memory rather than chasing indices into a centroid array (on a
  // million triangles the chase was most of the build).
  // The centroids go into floats relative to the box of the vertices, in units of a power of two
  // near its longest extent (so in [0, 2] whatever the coordinates' scale, without overflow or
  // underflow, and with the box's proportions): a monotone map on each axis, which the splits
  // need alone.
  const Aabb box = bounding_box(mesh.V);
  const double longest = box.extent().maxCoeff();
  const int unit = std::isfinite(longest) && longest > 0 ? std::ilogb(longest) : 0;
  std::vector<BuildItem> items(n);
#pragma omp parallel for schedule(static) if (n >= kParallelBuild)
  for (int f = 0; f < n; ++f) {
    prefetch_corners_ahead(mesh, f);
    const Tri& t = mesh.F[f];
    const Vec3 centre = triangle_box(mesh.V[t[0]], mesh.V[t[1]], mesh.V[t[2]]).center();
    Eigen::Vector3f key;
    for (int k = 0; k < 3; ++k) {
      key[k] = static_cast<float>(std::ldexp(centre[k] - box.min[k], -unit));
    }
    items[f] = {key, f};
  }
  leaf_size = std::max(1, leaf_size);
  nodes_.reserve(most_nodes(n, leaf_size));
  // What split_items copies large ranges into, and back: the build ping-pongs between the two.
  std::vector<BuildItem> spare(n >= kBinnedSplit ? n : 0);
  if (n >= kParallelBuild) {
    build_parallel(items.data(), spare.data(), n, leaf_size);
  } else {
    build(items.data(), items.data(), spare.data(), 0, n, leaf_size, nodes_);
  }
  spare = std::vector<BuildItem>();
  order_.resize(n);
  for (int i = 0; i < n; ++i) order_[i] = items[i].face;
  // Gone before the points come: their pages reuse the items'.
  items = std::vector<BuildItem>();
  number_points();
  fill_leaf_slots();
  // Boxes bottom-up: children follow their parent, so back to front children come first.
  refit_boxes();
  fit_slabs();
}

void TriangleBvh::number_points() {
  const long n = static_cast<long>(order_.size());
  std::vector<int> point_of(mesh_->V.size(), -1);
  slot_corners_.resize(n);
  point_source_.clear();
  point_source_.reserve(mesh_->V.size());
  for (long i = 0; i < n; ++i) {
    if (i + kPrefetchAhead < n) __builtin_prefetch(mesh_->F.data() + order_[i + kPrefetchAhead]);
    const Tri& t = mesh_->F[order_[i]];
    for (int k = 0; k < 3; ++k) {
      int& p = point_of[t[k]];
      if (p < 0) {
        p = static_cast<int>(point_source_.size());
        point_source_.push_back(t[k]);
      }
      slot_corners_[i][k] = p;
    }
  }
}

void TriangleBvh::fill_leaf_slots() {
  const long m = static_cast<long>(point_source_.size());
  points_.resize(m);
#pragma omp parallel for schedule(static) if (m >= kParallelBuild)
  for (long j = 0; j < m; ++j) {
    if (j + kPrefetchAhead < m)
      __builtin_prefetch(mesh_->V.data() + point_source_[j + kPrefetchAhead]);
    points_[j] = mesh_->V[point_source_[j]];
  }
  const long n = static_cast<long>(order_.size());
  sound_.resize(n);
#pragma omp parallel for schedule(static) if (n >= kParallelBuild)
  for (long i = 0; i < n; ++i) {
    const Vec3 &p0 = corner(i, 0), &p1 = corner(i, 1), &p2 = corner(i, 2);
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    sound_[i] = e1.cross(e2).squaredNorm() > 1e-12 * e1.squaredNorm() * e2.squaredNorm();
  }
}

int TriangleBvh::split_items(BuildItem* items, BuildItem* spare, int begin, int end, int leaf_size,
                             bool* moved) {
  *moved = false;
  Aabb cbox;
  for (int i = begin; i < end; ++i) cbox.extend(items[i].centroid.cast<double>());
  const Vec3 ext = cbox.extent();
  if (end - begin <= leaf_size) return -1;
  const int mid = begin + (end - begin) / 2;
  // Triangles at one centroid (copies, or a fan about a point) are split as they come: a leaf
  // of them all would be read whole by every query near them.
  if (!(ext.maxCoeff() > 0)) return mid;
  int axis = 0;
  ext.maxCoeff(&axis);
  auto less = [axis](const BuildItem& a, const BuildItem& b) {
    return a.centroid[axis] < b.centroid[axis];
  };
  if (end - begin < kBinnedSplit || !std::isfinite(ext[axis])) {
    std::nth_element(items + begin, items + mid, items + end, less);
    return mid;
  }
  // The halves nth_element makes (the same sets, but among items tied at the median), without
  // its branch on every item of a large range, which mispredicts half the time: the centroids
  // are binned along the axis (about 4 to a bin; a bin is a monotone function of the
  // coordinate), copied in order into the spare buffer with the bins below the median's first,
  // its bin next and those above last (the counts place each), and only the median's bin is left
  // for nth_element. A bin is computed twice rather than stored: storing costs fresh pages on
  // every split.
  const int bins = std::min(kSplitBins, (end - begin) / 4);
  const double lo = cbox.min[axis], scale = bins / ext[axis];
  auto bin = [&](const BuildItem& item) {
    return std::min(bins - 1, static_cast<int>((item.centroid[axis] - lo) * scale));
  };
  std::array<int, kSplitBins> count;
  std::fill(count.begin(), count.begin() + bins, 0);
  for (int i = begin; i < end; ++i) ++count[bin(items[i])];
  int median_bin = 0, below = 0;
  while (below + count[median_bin] <= mid - begin) below += count[median_bin++];
  std::array<int, 3> next = {begin, begin + below, begin + below + count[median_bin]};
  const int middle_begin = next[1], middle_end = next[2];
  for (int i = begin; i < end; ++i) {
    const int b = bin(items[i]);
    spare[next[(b >= median_bin) + (b > median_bin)]++] = items[i];
  }
  std::nth_element(spare + middle_begin, spare + mid, spare + middle_end, less);
  *moved = true;
  return mid;
}

int TriangleBvh::build(BuildItem* home, BuildItem* items, BuildItem* spare, int begin, int end,
                       int leaf_size, std::vector<Node>& out) {
  const int index = static_cast<int>(out.size());
  out.emplace_back();
  bool moved = false;
  const int mid = split_items(items, spare, begin, end, leaf_size, &moved);
  if (moved) std::swap(items, spare);
  if (mid < 0) {
    if (items != home) std::copy(items + begin, items + end, home + begin);
    out[index].first = begin;
    out[index].count = end - begin;
    return index;
  }
  build(home, items, spare, begin, mid, leaf_size, out);
  const int right = build(home, items, spare, mid, end, leaf_size, out);
  out[index].right = right;
  return index;
}

// The tree build() makes, in threads: the top levels are split here, the subtrees below them are
// built apart into their own arrays, then copied in depth-first order with their child indices
// shifted. The splits are the same, so the tree is the same.
void TriangleBvh::build_parallel(BuildItem* home, BuildItem* spare, int n, int leaf_size) {
  constexpr int kTopLevels = 4;  // 16 subtrees for the threads to share
  struct Range {
    int begin, end;
    BuildItem *items, *spare;  // the buffer that holds the range, and the other
  };
  std::vector<Range> tasks;
  std::vector<char> inner;  // the top walk in depth-first order: split here, or left to a task
  auto split_top = [&](auto&& self, BuildItem* items, BuildItem* other, int begin, int end,
                       int depth) -> void {
    bool moved = false;
    const int mid =
        depth < kTopLevels ? split_items(items, other, begin, end, leaf_size, &moved) : -1;
    if (moved) std::swap(items, other);
    inner.push_back(mid >= 0);
    if (mid < 0) {
      tasks.push_back({begin, end, items, other});
      return;
    }
    self(self, items, other, begin, mid, depth + 1);
    self(self, items, other, mid, end, depth + 1);
  };
  split_top(split_top, home, spare, 0, n, 0);
  std::vector<std::vector<Node>> subtrees(tasks.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long i = 0; i < static_cast<long>(tasks.size()); ++i) {
    const Range& task = tasks[i];
    subtrees[i].reserve(most_nodes(task.end - task.begin, leaf_size));
    build(home, task.items, task.spare, task.begin, task.end, leaf_size, subtrees[i]);
  }
  size_t next_inner = 0, next_task = 0;
  auto emit = [&](auto&& self) -> void {
    if (!inner[next_inner++]) {
      const int base = static_cast<int>(nodes_.size());
      for (Node node : subtrees[next_task++]) {
        if (node.count == 0) node.right += base;
        nodes_.push_back(node);
      }
      return;
    }
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    self(self);
    const int right = static_cast<int>(nodes_.size());
    self(self);
    nodes_[index].right = right;
  };
  emit(emit);
}

void TriangleBvh::refit() {
  fill_leaf_slots();
  refit_boxes();
  fit_slabs();
}

void TriangleBvh::refit(const Mesh& mesh) {
  mesh_ = &mesh;
  refit();
}

void TriangleBvh::refit_boxes() {
  // Children follow their parent in the array: back to front, children are done first.
  for (int i = static_cast<int>(nodes_.size()) - 1; i >= 0; --i) {
    Node& node = nodes_[i];
    Aabb box;
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k) box.extend(slot_box(k));
    } else {
      box.extend(nodes_[i + 1].box);
      box.extend(nodes_[node.right].box);
    }
    node.box = box;
  }
}

TriangleBvh TriangleBvh::boxes_only(const Mesh& mesh) { return TriangleBvh(mesh, 8, false); }

void TriangleBvh::fit_slabs() {
  const long m = static_cast<long>(nodes_.size());
  if (m == 0) return;
  const Aabb& root = nodes_[0].box;
  coord_scale_ = root.min.cwiseAbs().cwiseMax(root.max.cwiseAbs()).sum();
  if (!slabs_) return;
  // Bottom-up: each node's area-weighted normal sum, total area and range of leaf slots.
  std::vector<Vec3> normal_sum(m);
  std::vector<double> area_sum(m);
  std::vector<int> begin(m), end(m);
  for (long i = m - 1; i >= 0; --i) {
    const Node& node = nodes_[i];
    if (node.count > 0) {
      Vec3 sum = Vec3::Zero();
      double area = 0;
      for (int k = node.first; k < node.first + node.count; ++k) {
        const Vec3 n = (corner(k, 1) - corner(k, 0)).cross(corner(k, 2) - corner(k, 0));
        sum += n;
        area += n.norm();
      }
      normal_sum[i] = sum;
      area_sum[i] = area;
      begin[i] = node.first;
      end[i] = node.first + node.count;
    } else {
      normal_sum[i] = normal_sum[i + 1] + normal_sum[node.right];
      area_sum[i] = area_sum[i + 1] + area_sum[node.right];
      begin[i] = begin[i + 1];
      end[i] = end[node.right];
    }
  }
#pragma omp parallel for schedule(dynamic, 256) if (m >= kParallelBuild / 4)
  for (long i = 0; i < m; ++i) {
    Node& node = nodes_[i];
    node.lo = 1;
    node.hi = 0;
    const double len = normal_sum[i].norm();
    if (end[i] - begin[i] > kMostSlabTriangles || !(len > 0) ||
        len < kSlabAgreement * area_sum[i]) {
      continue;
    }
    const Vec3 unit = normal_sum[i] / len;
    node.axis = {static_cast<float>(unit.x()), static_cast<float>(unit.y()),
                 static_cast<float>(unit.z())};
    const Vec3 axis(node.axis[0], node.axis[1], node.axis[2]);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int k = begin[i]; k < end[i]; ++k) {
      for (int j : slot_corners_[k]) {
        const double d = axis.dot(points_[j]);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    }
    node.lo = lo;
    node.hi = hi;
  }
}

TriangleBvh::Closest TriangleBvh::closest_point(const Vec3& p, double max_distance_sq) const {
  Closest best;
  best.distance_sq = max_distance_sq;
  if (nodes_.empty()) return best;
  // Nearest-first: push the farther child first so the nearer one is popped next.
  struct Entry {
    int node;
    double d2;
  };
  // A lower bound on the distance from p to a node's triangles by its slab (0: none).
  const double margin = 1e-9 * (coord_scale_ + p.cwiseAbs().sum());
  const double tiny = margin * margin;
  auto slab_gap_sq = [&](const Node& node) {
    if (node.lo > node.hi) return 0.0;
    const double d = Vec3(node.axis[0], node.axis[1], node.axis[2]).dot(p);
    const double gap = (std::max(d - node.hi, node.lo - d) - margin) / kAxisLength;
    return gap > 0 ? gap * gap : 0.0;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = {0, point_gap_sq(p, nodes_[0].box)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > best.distance_sq) continue;
    const Node& node = nodes_[e.node];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        // A triangle whose box is further than the best so far is too (the margin, far above
        // rounding, keeps one that the exact test could find nearer).
        if (point_gap_sq(p, slot_box(i)) > best.distance_sq * (1 + 1e-9) + tiny) continue;
        const int f = order_[i];
        const Vec3 q = closest_point_on_triangle(p, corner(i, 0), corner(i, 1), corner(i, 2));
        const double d2 = (q - p).squaredNorm();
        if (d2 < best.distance_sq || best.face < 0) {
          if (d2 <= best.distance_sq) {
            best.face = f;
            best.point = q;
            best.distance_sq = d2;
          }
        }
      }
      continue;
    }
    // The walk goes nearer box first; a node is dropped when its box or its slab is further
    // than the best so far (the order, and so the answer among equally near triangles, is the
    // boxes' alone).
    const int l = e.node + 1, r = node.right;
    const double dl = point_gap_sq(p, nodes_[l].box);
    const double dr = point_gap_sq(p, nodes_[r].box);
    const double bl = std::max(dl, slab_gap_sq(nodes_[l])),
                 br = std::max(dr, slab_gap_sq(nodes_[r]));
    if (dl <= dr) {
      stack[top++] = {r, br};
      stack[top++] = {l, bl};
    } else {
      stack[top++] = {l, bl};
      stack[top++] = {r, br};
    }
  }
  return best;
}

bool TriangleBvh::any_within(const Vec3& p, double max_distance_sq) const {
  // closest_point's tests with its bound as it stands until it finds a triangle: whatever the
  // order, a triangle passes them here exactly when one passes them there.
  if (nodes_.empty()) return false;
  const double margin = 1e-9 * (coord_scale_ + p.cwiseAbs().sum());
  const double tiny = margin * margin;
  auto slab_gap_sq = [&](const Node& node) {
    if (node.lo > node.hi) return 0.0;
    const double d = Vec3(node.axis[0], node.axis[1], node.axis[2]).dot(p);
    const double gap = (std::max(d - node.hi, node.lo - d) - margin) / kAxisLength;
    return gap > 0 ? gap * gap : 0.0;
  };
  const double leaf_bound = max_distance_sq * (1 + 1e-9) + tiny;
  return walk(
             [&](int index, double&) {
               const Node& node = nodes_[index];
               const double d2 = point_gap_sq(p, node.box);
               return (index == 0 ? d2 : std::max(d2, slab_gap_sq(node))) <= max_distance_sq;
             },
             [&](int i) {
               if (point_gap_sq(p, slot_box(i)) > leaf_bound) return false;
               return (closest_point_on_triangle(p, corner(i, 0), corner(i, 1), corner(i, 2)) - p)
                          .squaredNorm() <= max_distance_sq;
             }) >= 0;
}

bool TriangleBvh::face_within(int face, const Vec3& a, const Vec3& b, const Vec3& c,
                              double r) const {
  const Tri& t = mesh_->F[face];
  const Vec3 &p0 = mesh_->V[t[0]], &p1 = mesh_->V[t[1]], &p2 = mesh_->V[t[2]];
  return pair_within(a, b, c, p0, p1, p2, r);
}

// The whole-node bounds of a query for the triangles within r of triangle (a, b, c): a node is
// walked when its box is within r of the query's box, its slab (if any) within r of the query on
// the slab's axis, and its box (or slab) not wholly beyond the query's plane by more than r. Each
// bound carries a margin far above rounding, so that a node is dropped only when none of its
// triangles can be within r.
struct TriangleBvh::TriangleReach {
  TriangleReach(const TriangleBvh& bvh, const Vec3& a, const Vec3& b, const Vec3& c, double r)
      : a(a),
        b(b),
        c(c),
        query(triangle_box(a, b, c)),
        r(r),
        r2(r * r),
        n((b - a).cross(c - a)),
        len(n.norm()),
        use_plane(r > 0 && len > 0),
        rl(r * len) {
    n_abs = n.cwiseAbs();
    two_a = 2 * a;
    slack_a = 1e-9 * (2 * rl + len * two_a.cwiseAbs().sum());
    query_size = query.extent().sum();
    slab_slack = 1e-9 * len * (r + bvh.coord_scale_ + a.cwiseAbs().sum());
    slab_limit =
        r * kAxisLength +
        1e-9 * (r + bvh.coord_scale_ + query.min.cwiseAbs().cwiseMax(query.max.cwiseAbs()).sum());
  }

  // May `node` hold a triangle within r? gap_sq: the squared gap between the boxes.
  bool may_hold(const Node& node, double* gap_sq) const {
    *gap_sq = box_gap_sq(query, node.box);
    return *gap_sq <= r2 && !slab_apart(node) && !(use_plane && beyond(node));
  }

  // A node whose slab lies more than r from the query on the slab's axis holds no triangle
  // within r (the margin covers rounding, the axis's length included).
  bool slab_apart(const Node& node) const {
    if (node.lo > node.hi) return false;
    const Vec3 axis(node.axis[0], node.axis[1], node.axis[2]);
    const double da = axis.dot(a), db = axis.dot(b), dc = axis.dot(c);
    return std::min({da, db, dc}) - node.hi > slab_limit ||
           node.lo - std::max({da, db, dc}) > slab_limit;
  }

  // A node whose box lies wholly beyond the plane by more than r (and a rounding margin) holds
  // only triangles that lie so (triangle_within_face's leaf test drops them). In doubled
  // coordinates: centre c, extent h. With a slab, n = alpha * axis + w (w across the axis): on
  // the node's triangles axis . p is within [lo, hi] and w . p within the box's span, which
  // bounds n . p far more tightly than the box alone when the query runs along the surface.
  bool beyond(const Node& node) const {
    const Aabb& box = node.box;
    if (node.lo <= node.hi) {
      const Vec3 axis(node.axis[0], node.axis[1], node.axis[2]);
      const double alpha = n.dot(axis);
      const Vec3 w = n - alpha * axis;
      const Vec3 half = 0.5 * (box.max - box.min);
      const double across = w.dot(0.5 * (box.min + box.max) - a), spread = w.cwiseAbs().dot(half);
      const double along = axis.dot(a);
      const double lo = node.lo - along, hi = node.hi - along;
      const double low = (alpha >= 0 ? alpha * lo : alpha * hi) + across - spread;
      const double high = (alpha >= 0 ? alpha * hi : alpha * lo) + across + spread;
      return low > rl + slab_slack || high < -(rl + slab_slack);
    }
    const Vec3 mid = box.min + box.max, h = box.max - box.min;
    if (h.sum() > query_size) return false;  // a large box rarely lies beyond
    const double slack = slack_a + 1e-9 * len * (mid.cwiseAbs().sum() + h.sum());
    return std::abs(n.dot(mid - two_a)) - n_abs.dot(h) > 2 * rl + slack;
  }

  const Vec3 &a, &b, &c;
  const Aabb query;
  const double r, r2;
  const Vec3 n;  // the query's normal, unnormalised
  const double len;
  const bool use_plane;
  const double rl;
  Vec3 n_abs, two_a;
  double slack_a = 0, query_size = 0, slab_slack = 0, slab_limit = 0;
};

int TriangleBvh::triangle_within_face(const Vec3& a, const Vec3& b, const Vec3& c, double r) const {
  const TriangleReach reach(*this, a, b, c, r);
  const Aabb& query = reach.query;
  const double r2 = reach.r2;
  // Most triangles near the query lie wholly more than r beyond its plane (a cage triangle held
  // off a surface it runs along). triangles_within rejects them first; the leaf test below makes
  // that test with the same arithmetic, so it answers the same, without the call and with the
  // plane computed once. (For r = 0 triangles_intersect is called, which works differently.)
  const Vec3& n = reach.n;
  const bool use_plane = reach.use_plane;
  const double rl = reach.rl;
  // Most of the rest lie beside the query, more than r beyond one of its edges, where
  // triangles_within only answers after all its distance and crossing tests. Projected on the
  // edge's outward normal m, the query spans up to hi and a triangle beyond from lo on: lo - hi >
  // r |m| bounds their distance from below. The margin keeps rounding (1e-16 relative) from
  // ever dropping a triangle the exact test would find: only triangles certainly further than r
  // are dropped, so the answer does not change. Not for slivers (sine of the angle below 1e-6):
  // the crossing test's dead zone around a sliver's ill-defined plane is wide.
  struct EdgeAxis {
    Vec3 m;
    double hi, limit;
  };
  std::array<EdgeAxis, 3> axes;
  double slab_edge = 0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (use_plane) {
    const double scale = query.min.cwiseAbs().cwiseMax(query.max.cwiseAbs()).sum() + 3 * r;
    const Vec3* corners[3] = {&a, &b, &c};
    for (int i = 0; i < 3; ++i) {
      const Vec3& s = *corners[i];
      EdgeAxis& e = axes[i];
      e.m = (*corners[(i + 1) % 3] - s).cross(n);
      e.hi = std::max({e.m.dot(a - s), e.m.dot(b - s), e.m.dot(c - s)});
      e.limit = e.m.norm() * (r + 1e-9 * (r + scale));
    }
    // The slab of points within r of the query's plane, widened for the rounding of a corner's
    // height above it (a corner may lie as far out as the model's largest coordinate), and by how
    // far the query's own corners lie off its computed plane (a sliver's normal is rounded).
    slab_edge = rl + 1e-9 * reach.len * (r + scale + coord_scale_) +
                std::max(std::abs(n.dot(b - a)), std::abs(n.dot(c - a)));
  }
  // Can triangle f lie within r? The cheap rejections first, then the exact test.
  auto leaf_hit = [&](int slot) {
    if (box_gap_sq(query, slot_box(slot)) > r2) return false;
    const Vec3 &p0 = corner(slot, 0), &p1 = corner(slot, 1), &p2 = corner(slot, 2);
    if (use_plane) {
      const double d0 = n.dot(p0 - a), d1 = n.dot(p1 - a), d2 = n.dot(p2 - a);
      if ((d0 > rl && d1 > rl && d2 > rl) || (d0 < -rl && d1 < -rl && d2 < -rl)) return false;
      if (sound_[slot]) {
        const Vec3* corners[3] = {&a, &b, &c};
        double q[3][3];
        for (int i = 0; i < 3; ++i) {
          const EdgeAxis& e = axes[i];
          const Vec3& s = *corners[i];
          q[i][0] = e.m.dot(p0 - s) - e.hi;
          q[i][1] = e.m.dot(p1 - s) - e.hi;
          q[i][2] = e.m.dot(p2 - s) - e.hi;
          if (std::min({q[i][0], q[i][1], q[i][2]}) > e.limit) return false;
        }
        // A long triangle can cross the query's slab far beside the query while its corners
        // lie on all sides of it (a needle of a fan passing under the query): then the part of
        // it within the slab, a polygon whose corners are the triangle's corners in the slab and
        // where its edges cross the slab's planes, must reach within r of each edge's plane.
        const double d[3] = {d0, d1, d2};
        if (std::max({d0, d1, d2}) > slab_edge || std::min({d0, d1, d2}) < -slab_edge) {
          double lo[3] = {kInf, kInf, kInf};
          auto take = [&](int j, int k, double t) {
            for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], q[i][j] + t * (q[i][k] - q[i][j]));
          };
          for (int j = 0; j < 3; ++j) {
            if (std::abs(d[j]) <= slab_edge) take(j, j, 0);
            const int k = (j + 1) % 3;
            for (double level : {slab_edge, -slab_edge}) {
              if ((d[j] < level) != (d[k] < level)) take(j, k, (level - d[j]) / (d[k] - d[j]));
            }
          }
          // (lo stays infinite only if a height or a projection is not finite: then keep it.)
          if ((lo[0] > axes[0].limit || lo[1] > axes[1].limit || lo[2] > axes[2].limit) &&
              lo[0] < kInf && lo[1] < kInf && lo[2] < kInf) {
            return false;
          }
        }
      }
    }
    return pair_within(a, b, c, p0, p1, p2, r);
  };
  // The answer is whether any triangle passes, whatever the order: the nearer child is walked
  // first, where a triangle within r is likelier, so that the walk stops sooner.
  const int slot = walk(
      [&](int index, double& gap_sq) { return reach.may_hold(nodes_[index], &gap_sq); }, leaf_hit);
  return slot < 0 ? -1 : order_[slot];
}

void TriangleBvh::for_each_near_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double r,
                                         const std::function<bool(int)>& visit) const {
  const TriangleReach reach(*this, a, b, c, r);
  walk([&](int index, double& gap_sq) { return reach.may_hold(nodes_[index], &gap_sq); },
       [&](int slot) {
         return box_gap_sq(reach.query, slot_box(slot)) <= reach.r2 && !visit(order_[slot]);
       });
}

bool TriangleBvh::segment_within(const Vec3& p, const Vec3& q, double r) const {
  Aabb query;
  query.extend(p);
  query.extend(q);
  const double r2 = r * r;
  return walk([&](int node, double&) { return box_gap_sq(query, nodes_[node].box) <= r2; },
              [&](int i) {
                const Vec3 &p0 = corner(i, 0), &p1 = corner(i, 1), &p2 = corner(i, 2);
                if (segment_intersects_triangle(p, q, p0, p1, p2)) return true;
                return std::min({point_triangle_distance_sq(p, p0, p1, p2),
                                 point_triangle_distance_sq(q, p0, p1, p2),
                                 segment_segment_distance_sq(p, q, p0, p1),
                                 segment_segment_distance_sq(p, q, p1, p2),
                                 segment_segment_distance_sq(p, q, p2, p0)}) <= r2;
              }) >= 0;
}

bool TriangleBvh::segment_hits(const Vec3& p, const Vec3& q) const {
  Aabb query;
  query.extend(p);
  query.extend(q);
  return walk([&](int node, double&) { return box_gap_sq(query, nodes_[node].box) <= 0; },
              [&](int i) {
                return segment_intersects_triangle(p, q, corner(i, 0), corner(i, 1), corner(i, 2));
              }) >= 0;
}

TriangleBvh::Hit TriangleBvh::first_hit(const Vec3& p, const Vec3& q) const {
  const Vec3 dir = q - p;
  const Vec3 inv = dir.cwiseInverse();
  // Boxes grown by far more than the rounding of the slab test: no box that the segment touches
  // is missed (the exact test decides).
  const Vec3 pad = Vec3::Constant(1e-9 * (coord_scale_ + p.cwiseAbs().sum() + q.cwiseAbs().sum()));
  auto meets = [&](const Aabb& box, double* enter) {
    return ray_meets_box(p, inv, Aabb{box.min - pad, box.max + pad}, 1.0, enter);
  };
  Hit best;
  best.t = std::numeric_limits<double>::infinity();
  walk([&](int node, double& key) { return meets(nodes_[node].box, &key) && key <= best.t; },
       [&](int i) {
         double enter = 0;
         if (!meets(slot_box(i), &enter) || enter > best.t) return false;
         const Vec3 &a = corner(i, 0), &b = corner(i, 1), &c = corner(i, 2);
         if (!segment_intersects_triangle(p, q, a, b, c)) return false;
         const Vec3 n = (b - a).cross(c - a);
         const double along = n.dot(dir);
         const double t = along != 0 ? std::clamp(n.dot(a - p) / along, 0.0, 1.0) : 0.0;
         if (t < best.t || (t == best.t && order_[i] < best.face)) best = {order_[i], t};
         return false;
       });
  if (best.face < 0) best.t = 0;
  return best;
}

bool TriangleBvh::corner_in_tetrahedron(const Vec3& a, const Vec3& b, const Vec3& c,
                                        const Vec3& d) const {
  Aabb tet;
  for (const Vec3* p : {&a, &b, &c, &d}) tet.extend(*p);
  // point_in_tetrahedron's four volumes, as functions of p: s_i(p) = g_i . (p - o_i) / 6, all of
  // the sign of the tetrahedron's own volume (flat: taken as positive) when p is in it.
  const double sign = tetrahedron_volume(a, b, c, d) < 0 ? -1 : 1;
  const std::array<Vec3, 4> g = {sign * (d - b).cross(c - b), sign * (c - a).cross(d - a),
                                 sign * (d - a).cross(b - a), sign * (b - a).cross(c - a)};
  const std::array<const Vec3*, 4> o = {&b, &a, &a, &a};
  // Over a box of centre m and half extent h, g . (p - o) spans g . (m - o) -+ |g| . h. Whole
  // nodes are judged only where that clears the rounding of either side's arithmetic by far
  // (1e-9 of the largest product of three coordinate spans), so no node is judged otherwise
  // than point_in_tetrahedron would judge every corner in it.
  const double scale = tet.min.cwiseAbs().cwiseMax(tet.max.cwiseAbs()).sum() + coord_scale_;
  bool inside = false;
  const int found = walk(
      [&](int index, double&) {
        const Aabb& box = nodes_[index].box;
        if (inside || box_gap_sq(tet, box) > 0) return false;
        const Vec3 m = 0.5 * (box.min + box.max), h = 0.5 * (box.max - box.min);
        const double span = scale + h.sum();
        const double margin = 1e-9 * span * span * span;
        bool all_inside = true;
        for (int i = 0; i < 4; ++i) {
          const double mid = g[i].dot(m - *o[i]), reach = g[i].cwiseAbs().dot(h);
          if (mid + reach < -margin) return false;  // all beyond face i
          all_inside = all_inside && mid - reach > margin;
        }
        inside = all_inside;  // a node holds a triangle, and so its corners
        return !inside;
      },
      [&](int i) {
        if (box_gap_sq(tet, slot_box(i)) > 0) return false;
        for (int j : slot_corners_[i]) {
          if (point_in_tetrahedron(points_[j], a, b, c, d)) return true;
        }
        return false;
      });
  return inside || found >= 0;
}

int TriangleBvh::count_ray_hits(const Vec3& origin, const Vec3& dir) const {
  const Vec3 inv = dir.cwiseInverse();
  int hits = 0;
  walk([&](int node, double&) { return ray_meets_box(origin, inv, nodes_[node].box); },
       [&](int i) {
         hits += ray_hits_triangle(origin, dir, corner(i, 0), corner(i, 1), corner(i, 2));
         return false;
       });
  return hits;
}

double TriangleBvh::winding_number(const Vec3& p) const {
  double sum = 0;
  for (const Tri& t : mesh_->F)
    sum += solid_angle(p, mesh_->V[t[0]], mesh_->V[t[1]], mesh_->V[t[2]]);
  return sum / (4.0 * M_PI);
}

}  // namespace autocage
