// The model's connected pieces, each with its box and one vertex, for the question a collapse
// asks (decimate_to_model.h): which pieces could lie wholly inside a region bounded by surfaces
// that none of them meets? Such a piece is wholly inside or wholly outside, so one of its vertices
// decides, and only a piece whose box fits in the region's box can be inside.
#pragma once

#include <vector>

#include "core/mesh.h"

namespace autocage {

class ModelPieces {
 public:
  ModelPieces() = default;
  /// Pieces are joined through shared vertices and through vertices at the same position (a soup
  /// of triangles that meet at their corners is one piece).
  explicit ModelPieces(const Mesh& model);

  int count() const { return static_cast<int>(boxes_.size()); }

  /// Calls visit(vertex) with one vertex of every piece whose box lies within `box`; stops when
  /// visit returns false, and then returns false.
  template <class Visit>
  bool for_each_inside(const Aabb& box, Visit&& visit) const;
  /// The same, but an inner node of the pieces' tree that lies within `box` (its pieces, more
  /// than a leaf's, would all be visited) is first put to decide(node's box), which may answer
  /// for them all at once: 1 if visit would return true for every one (the walk skips the node),
  /// -1 if for one at least it would return false (the walk stops and returns false), 0 if it
  /// cannot tell (the walk goes into the node). A model of many small pieces (a soup of
  /// triangles) is then decided by a few nodes rather than piece by piece.
  template <class Decide, class Visit>
  bool for_each_inside(const Aabb& box, Decide&& decide, Visit&& visit) const;

 private:
  struct Node {
    Aabb box;
    int first = 0, count = 0;  // leaf: a range of order_ (count 0: inner node)
    int right = -1;            // inner: the right child (the left one follows the node)
  };
  int build(const std::vector<Vec3>& centres, int begin, int end);

  std::vector<Aabb> boxes_;  // by piece
  std::vector<int> vertex_;  // by piece: its lowest vertex index
  std::vector<int> order_;   // pieces in leaf order
  std::vector<Node> nodes_;
};

template <class Visit>
bool ModelPieces::for_each_inside(const Aabb& box, Visit&& visit) const {
  return for_each_inside(
      box, [](const Aabb&) { return 0; }, visit);
}

template <class Decide, class Visit>
bool ModelPieces::for_each_inside(const Aabb& box, Decide&& decide, Visit&& visit) const {
  if (nodes_.empty()) return true;
  auto overlaps = [&](const Aabb& b) {
    return (b.min.array() <= box.max.array()).all() && (box.min.array() <= b.max.array()).all();
  };
  auto within = [&](const Aabb& b) {
    return (b.min.array() >= box.min.array()).all() && (b.max.array() <= box.max.array()).all();
  };
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!overlaps(node.box)) continue;
    if (node.count == 0) {
      if (within(node.box)) {
        const int answer = decide(node.box);
        if (answer > 0) continue;
        if (answer < 0) return false;
      }
      stack[top++] = node.right;
      stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      if (within(boxes_[order_[i]]) && !visit(vertex_[order_[i]])) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace autocage
