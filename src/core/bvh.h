// A bounding volume hierarchy over a mesh's triangles (binned SAH build, flat node array), for
// the proximity queries that collision detection and validation make against a model of up to
// millions of triangles. Immutable after construction but for refit(); queries are thread-safe.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "core/mesh.h"

namespace autocage {

class TriangleBvh {
 public:
  TriangleBvh() = default;
  /// Keeps a reference to `mesh`: it must outlive the BVH and not change (but for positions,
  /// followed by refit()).
  explicit TriangleBvh(const Mesh& mesh, int leaf_size = 8) : TriangleBvh(mesh, leaf_size, true) {}
  /// Without slabs (see Node), for a BVH that is refitted often and queried only by
  /// for_each_near, which reads none (the contraction's over its own net).
  static TriangleBvh boxes_only(const Mesh& mesh);

  /// After the mesh's vertices moved (same triangles): recomputes the boxes, as a new BVH would
  /// have them, keeping the tree. Queries stay exact; they slow down if vertices moved far.
  void refit();
  /// The same for another mesh with the same triangles (a copy of the first one with its vertices
  /// moved), which the BVH refers to from then on.
  void refit(const Mesh& mesh);

  const Mesh& mesh() const { return *mesh_; }
  const Aabb& bounds() const { return nodes_.empty() ? empty_ : nodes_[0].box; }
  bool empty() const { return nodes_.empty(); }
  size_t triangles() const { return order_.size(); }

  struct Closest {
    int face = -1;
    Vec3 point = Vec3::Zero();
    double distance_sq = std::numeric_limits<double>::infinity();
  };
  /// Closest point of the mesh to p, looking no further than sqrt(max_distance_sq).
  Closest closest_point(const Vec3& p,
                        double max_distance_sq = std::numeric_limits<double>::infinity()) const;

  /// Is any mesh triangle within sqrt(max_distance_sq) of p? closest_point's answer (a face or
  /// none), without the search for the nearest: the first triangle found ends it.
  bool any_within(const Vec3& p, double max_distance_sq) const;

  /// Is any mesh triangle within distance r of triangle (a, b, c)? (r = 0: do they meet?)
  bool triangle_within(const Vec3& a, const Vec3& b, const Vec3& c, double r) const {
    return triangle_within_face(a, b, c, r) >= 0;
  }
  /// The same, naming a mesh triangle within r (-1: none).
  int triangle_within_face(const Vec3& a, const Vec3& b, const Vec3& c, double r) const;
  /// Is mesh triangle `face` within r of triangle (a, b, c)? The test triangle_within makes of
  /// each triangle, so a face found by one is found by the other.
  bool face_within(int face, const Vec3& a, const Vec3& b, const Vec3& c, double r) const;
  /// Is any mesh triangle within distance r of segment [p, q]?
  bool segment_within(const Vec3& p, const Vec3& q, double r) const;
  /// Does segment [p, q] cross any mesh triangle?
  bool segment_hits(const Vec3& p, const Vec3& q) const;
  struct Hit {
    int face = -1;  // -1: none
    double t = 0;   // where: p + t (q - p)
  };
  /// The mesh triangle that segment [p, q] meets first from p (segment_intersects_triangle of
  /// geometry.h), and where. A triangle whose plane holds the segment is met at its t of 0.
  Hit first_hit(const Vec3& p, const Vec3& q) const;

  /// Does a corner of a mesh triangle lie in tetrahedron (a, b, c, d), boundary included
  /// (point_in_tetrahedron of geometry.h, for the corners of the triangles whose boxes meet the
  /// tetrahedron's)? Nodes beyond one of its faces' planes are dropped whole, and a node wholly
  /// inside answers at once, so a query costs the nodes its faces pass near, not all those its
  /// box holds.
  bool corner_in_tetrahedron(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) const;

  /// Calls visit(face) for the triangles that may lie within r of triangle (a, b, c), depth
  /// first, nearer child first; stop by returning false. Those for_each_near(its box, r) visits,
  /// but for whole nodes that triangle_within's bounds prove further than r (beyond the query's
  /// plane, or its slab apart): on a dense model near the query, far fewer.
  void for_each_near_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double r,
                              const std::function<bool(int)>& visit) const;

  /// Corner k of the triangle in leaf slot `slot` (0 to triangles() - 1, leaf by leaf), for a
  /// pass over every triangle that needs no face index: the slots' corners lie near each other
  /// in memory, where the mesh's own order may scatter them.
  const Vec3& corner(int slot, int k) const { return points_[slot_corners_[slot][k]]; }

  /// Calls visit(face) for every triangle whose box meets `box` grown by r, depth first, left
  /// before right; stop by returning false.
  template <class Visit>
  void for_each_near(const Aabb& box, double r, Visit&& visit) const;

  /// Number of mesh triangles a ray from `origin` along `dir` crosses (for parity tests).
  int count_ray_hits(const Vec3& origin, const Vec3& dir) const;

  /// Generalised winding number of the mesh at p (Jacobson et al. 2013), sum of solid angles / 4pi.
  double winding_number(const Vec3& p) const;

 private:
  TriangleBvh(const Mesh& mesh, int leaf_size, bool slabs);
  // Depth-first layout: an inner node's left child follows it, `right` names the other.
  // Besides its box, a node bounds its triangles by a slab: every point p of them has
  // axis . p in [lo, hi], the axis being their mean normal (lo > hi: no slab, the triangles face
  // too many ways or are too many). On a gently curved patch the slab is far thinner than the box,
  // which is what lets a query hovering over the surface prune the node whole.
  struct Node {
    Aabb box;
    int first = 0;   // leaf: first index into order_
    int count = 0;   // leaf: number of triangles; 0 for an inner node
    int right = -1;  // inner: index of the right child
    std::array<float, 3> axis{};
    double lo = 1, hi = 0;
  };
  struct BuildItem {
    Eigen::Vector3f centroid;  // of the triangle's box, in floats: the split needs no more, and
    int face;                  // 16 bytes an item halve what each level of the build reads
  };
  struct TriangleReach;  // the whole-node bounds of a query for triangles near a triangle
  // Splits items[begin, end) at its median (-1: a leaf); *moved: the halves are now in spare.
  static int split_items(BuildItem* items, BuildItem* spare, int begin, int end, int leaf_size,
                         bool* moved);
  // The subtree of [begin, end), held by `items` (home or spare); its leaves' items end in home.
  static int build(BuildItem* home, BuildItem* items, BuildItem* spare, int begin, int end,
                   int leaf_size, std::vector<Node>& out);
  void build_parallel(BuildItem* home, BuildItem* spare, int n, int leaf_size);
  void number_points();
  void fill_leaf_slots();
  void refit_boxes();
  void fit_slabs();
  // Depth first from the root: test(node, key) says whether a node may hold what is sought, and
  // is asked before the node is stacked (a failing one costs no stack round trip); of two
  // children that pass, the one of smaller key (the left one on a tie) is walked first.
  // leaf(slot) returns true to stop the walk, which then returns that slot (-1: no leaf did).
  template <class Test, class Leaf>
  int walk(Test&& test, Leaf&& leaf) const;

  const Mesh* mesh_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<int> order_;  // triangle indices, leaves own contiguous ranges
  // The mesh's vertices (of its triangles) in the order the leaves first use them, and per leaf
  // slot i (the triangle order_[i]) its corners as indices into them: a leaf's triangles are read
  // from nearby memory rather than through the mesh's indices, at 36 bytes a triangle rather than
  // the 72 of a copy of its corners. point_source_: the mesh vertex of each point, for refit().
  std::vector<Vec3> points_;
  std::vector<int> point_source_;
  std::vector<Tri> slot_corners_;
  // Per leaf slot: is the triangle no sliver (the sine of its angle at the first corner is
  // 1e-6 or more)? Only such triangles are pruned by the query's edge planes.
  std::vector<unsigned char> sound_;
  // box_box_distance_sq of geometry.h, the same arithmetic, inlined in the traversal loops that
  // call it millions of times.
  static double box_gap_sq(const Aabb& a, const Aabb& b) {
    return (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(0.0).squaredNorm();
  }
  Aabb slot_box(int i) const {
    const Vec3 &c0 = corner(i, 0), &c1 = corner(i, 1), &c2 = corner(i, 2);
    return {c0.cwiseMin(c1).cwiseMin(c2), c0.cwiseMax(c1).cwiseMax(c2)};
  }
  Aabb empty_;
  bool slabs_ = true;
  double coord_scale_ = 0;  // largest |x| + |y| + |z| of a corner: sets the slabs' rounding margin
};

template <class Test, class Leaf>
int TriangleBvh::walk(Test&& test, Leaf&& leaf) const {
  double key = 0;
  if (nodes_.empty() || !test(0, key)) return -1;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const int index = stack[--top];
    const Node& node = nodes_[index];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        if (leaf(i)) return i;
      }
      continue;
    }
    const int left = index + 1, right = node.right;
    double key_left = 0, key_right = 0;
    const bool pass_left = test(left, key_left);
    const bool pass_right = test(right, key_right);
    if (pass_left && pass_right) {
      const bool right_first = key_right < key_left;
      stack[top++] = right_first ? left : right;
      stack[top++] = right_first ? right : left;
    } else if (pass_left) {
      stack[top++] = left;
    } else if (pass_right) {
      stack[top++] = right;
    }
  }
  return -1;
}

template <class Visit>
void TriangleBvh::for_each_near(const Aabb& box, double r, Visit&& visit) const {
  const double r2 = r * r;
  walk([&](int node, double&) { return box_gap_sq(box, nodes_[node].box) <= r2; },
       [&](int slot) { return box_gap_sq(box, slot_box(slot)) <= r2 && !visit(order_[slot]); });
}

}  // namespace autocage
