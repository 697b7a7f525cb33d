// Disjoint sets over the integers 0 .. n-1 (union-find with path halving), for grouping faces or
// vertices into pieces. The root of each set is its smallest element, so the roots, and whatever
// is numbered by them, do not depend on the order in which the sets were joined.
#pragma once

#include <cassert>
#include <numeric>
#include <vector>

namespace autocage {

class UnionFind {
 public:
  explicit UnionFind(int n = 0) { reset(n); }

  /// n singletons {0}, ..., {n-1}, reusing the storage.
  void reset(int n) {
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), 0);
  }

  int size() const { return static_cast<int>(parent_.size()); }

  /// The root of i's set: its smallest element.
  int find(int i) {
    assert(i >= 0 && i < size());
    while (parent_[i] != i) {
      assert(parent_[i] < i);
      i = parent_[i] = parent_[parent_[i]];
    }
    return i;
  }

  /// Joins the sets of a and b; false if they were one set already.
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b) {
      parent_[b] = a;
    } else {
      parent_[a] = b;
    }
    return true;
  }

  /// Is i the root of its set?
  bool is_root(int i) { return find(i) == i; }

 private:
  std::vector<int> parent_;  // parent_[i] <= i: a set's smallest element is its root
};

}  // namespace autocage
