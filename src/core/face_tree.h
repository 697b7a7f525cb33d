// A box hierarchy over the faces of a mesh that is being edited (decimation's self-intersection
// test).
#pragma once

#include <algorithm>
#include <vector>

#include "core/mesh.h"

namespace autocage {

/// Boxes of the live faces of a mesh being edited, in a hierarchy (median splits, leaves of a few
/// faces) whose node boxes only grow: when a face changes, the boxes above it widen until one
/// already holds the new box. Dead faces stay in their leaves and are skipped. The owner rebuilds
/// it when the boxes have grown loose. Unlike TriangleBvh (a static tree over a mesh's
/// triangles, with slabs, for exact proximity queries), it answers box queries while faces
/// change and die, one at a time.
class FaceTree {
 public:
  /// Every face alive, for good (a mesh edited in place, whose faces never die).
  void build(const std::vector<Aabb>& boxes) { build(boxes, nullptr); }

  /// `alive` must outlive the tree: dead faces are read off it while they die.
  void build(const std::vector<Aabb>& boxes, const std::vector<char>& alive) {
    build(boxes, &alive);
  }

  const Aabb& box(int f) const { return boxes_[f]; }

  void set_box(int f, const Aabb& box) {
    boxes_[f] = box;
    for (int n = leaf_of_[f]; n >= 0; n = nodes_[n].parent) {
      Aabb& b = nodes_[n].box;
      if ((b.min.array() <= box.min.array()).all() && (box.max.array() <= b.max.array()).all()) {
        break;  // and so do the boxes above
      }
      b.extend(box);
    }
  }

  /// Calls visit(f) for every live face whose box meets `query`; true as soon as a visit is.
  template <class Visit>
  bool any_of(const Aabb& query, Visit&& visit) {
    if (nodes_.empty()) return false;
    stack_.clear();
    stack_.push_back(0);
    while (!stack_.empty()) {
      const int n = stack_.back();
      stack_.pop_back();
      const Node& node = nodes_[n];
      if (!overlap(node.box, query)) continue;
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const int f = items_[i];
          if (alive(f) && overlap(boxes_[f], query) && visit(f)) return true;
        }
      } else {
        stack_.push_back(node.right);
        stack_.push_back(n + 1);
      }
    }
    return false;
  }

 private:
  void build(const std::vector<Aabb>& boxes, const std::vector<char>* alive) {
    boxes_ = boxes;
    alive_ = alive;
    items_.clear();
    for (size_t f = 0; f < boxes.size(); ++f) {
      if (this->alive(f)) items_.push_back(static_cast<int>(f));
    }
    leaf_of_.assign(boxes.size(), -1);
    nodes_.clear();
    centroids_.resize(boxes.size());
    for (int f : items_) centroids_[f] = boxes_[f].center();
    if (!items_.empty()) build_node(0, static_cast<int>(items_.size()), -1);
  }

  bool alive(size_t f) const { return !alive_ || (*alive_)[f]; }

  struct Node {
    Aabb box;
    int first = 0;   // leaf: first index into items_
    int count = 0;   // leaf: number of faces; 0 for an inner node
    int right = -1;  // inner: the right child (the left one follows the node)
    int parent = -1;
  };

  int build_node(int begin, int end, int parent) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_[index].parent = parent;
    Aabb box, centres;
    for (int i = begin; i < end; ++i) {
      box.extend(boxes_[items_[i]]);
      centres.extend(centroids_[items_[i]]);
    }
    nodes_[index].box = box;
    if (end - begin <= kLeafSize) {
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      for (int i = begin; i < end; ++i) leaf_of_[items_[i]] = index;
      return index;
    }
    int axis;
    centres.extent().maxCoeff(&axis);
    const int middle = (begin + end) / 2;
    std::nth_element(items_.begin() + begin, items_.begin() + middle, items_.begin() + end,
                     [&](int a, int b) {
                       const double ca = centroids_[a][axis], cb = centroids_[b][axis];
                       return ca < cb || (ca == cb && a < b);
                     });
    build_node(begin, middle, index);
    const int right = build_node(middle, end, index);
    nodes_[index].right = right;
    return index;
  }

  static constexpr int kLeafSize = 4;
  std::vector<Aabb> boxes_;  // by face; may be stale for dead faces
  const std::vector<char>* alive_ = nullptr;  // null: every face alive
  std::vector<Vec3> centroids_;
  std::vector<int> items_;
  std::vector<int> leaf_of_;
  std::vector<Node> nodes_;
  std::vector<int> stack_;
};

}  // namespace autocage
