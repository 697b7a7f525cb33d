// Connected pieces by union-find over the faces' vertices and over runs of equal positions, then a
// median-split tree over the pieces' boxes (leaves of a few pieces).
#include "core/model_pieces.h"

#include <algorithm>
#include <numeric>

#include "core/union_find.h"

namespace autocage {

namespace {

constexpr int kLeafPieces = 4;

}  // namespace

ModelPieces::ModelPieces(const Mesh& model) {
  const int n = static_cast<int>(model.V.size());
  UnionFind sets(n);
  for (const Tri& t : model.F) {
    sets.unite(t[0], t[1]);
    sets.unite(t[0], t[2]);
  }
  std::vector<int> by_position(n);
  std::iota(by_position.begin(), by_position.end(), 0);
  auto less = [&](int a, int b) {
    const Vec3 &p = model.V[a], &q = model.V[b];
    return p[0] != q[0] ? p[0] < q[0] : p[1] != q[1] ? p[1] < q[1] : p[2] < q[2];
  };
  std::sort(by_position.begin(), by_position.end(), less);
  for (int i = 1; i < n; ++i) {
    if (model.V[by_position[i]] == model.V[by_position[i - 1]]) {
      sets.unite(by_position[i], by_position[i - 1]);
    }
  }
  // A root is its piece's lowest vertex.
  std::vector<int> piece(n, -1);
  for (int x = 0; x < n; ++x) {
    const int root = sets.find(x);
    if (piece[root] < 0) {
      piece[root] = static_cast<int>(boxes_.size());
      boxes_.emplace_back();
      vertex_.push_back(root);
    }
    boxes_[piece[root]].extend(model.V[x]);
  }
  order_.resize(boxes_.size());
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Vec3> centres(boxes_.size());
  for (size_t i = 0; i < boxes_.size(); ++i) centres[i] = boxes_[i].center();
  if (!order_.empty()) build(centres, 0, static_cast<int>(order_.size()));
}

int ModelPieces::build(const std::vector<Vec3>& centres, int begin, int end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafPieces) {
    Aabb box;
    for (int i = begin; i < end; ++i) box.extend(boxes_[order_[i]]);
    nodes_[index].box = box;
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  Aabb spread;
  for (int i = begin; i < end; ++i) spread.extend(centres[order_[i]]);
  int axis = 0;
  spread.extent().maxCoeff(&axis);
  const int middle = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](int a, int b) {
                     const double ca = centres[a][axis], cb = centres[b][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  const int left = build(centres, begin, middle);
  const int right = build(centres, middle, end);
  Aabb box = nodes_[left].box;
  box.extend(nodes_[right].box);
  nodes_[index].box = box;
  nodes_[index].right = right;
  return index;
}

}  // namespace autocage
