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

 private:
  struct Node {
    Aabb box;
    int first = 0, count = 0;  // leaf: a range of order_ (count 0: inner node)
    int right = -1;            // inner: the right child (the left one follows the node)
  };
  int build(int begin, int end);

  std::vector<Aabb> boxes_;  // by piece
  std::vector<int> vertex_;  // by piece: its lowest vertex index
  std::vector<int> order_;   // pieces in leaf order
  std::vector<Node> nodes_;
};

template <class Visit>
bool ModelPieces::for_each_inside(const Aabb& box, Visit&& visit) const {
  if (nodes_.empty()) return true;
  auto overlaps = [&](const Aabb& b) {
    return (b.min.array() <= box.max.array()).all() && (box.min.array() <= b.max.array()).all();
  };
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!overlaps(node.box)) continue;
    if (node.count == 0) {
      stack[top++] = node.right;
      stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const Aabb& b = boxes_[order_[i]];
      if ((b.min.array() >= box.min.array()).all() && (b.max.array() <= box.max.array()).all() &&
          !visit(vertex_[order_[i]])) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace autocage
