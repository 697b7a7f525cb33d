// Per-element marks cleared in constant time, for scratch sets in loops that must not allocate.
#pragma once

#include <vector>

namespace autocage {

/// Marks on vertices or faces (0 to n - 1) that are all cleared at once by moving to a new stamp.
class Marks {
 public:
  explicit Marks(size_t n = 0) : stamp_(n, 0) {}
  void clear() { ++current_; }
  void set(int i) { stamp_[i] = current_; }
  bool test(int i) const { return stamp_[i] == current_; }
  // Sets the mark and says whether it was already set.
  bool test_and_set(int i) {
    const bool was = stamp_[i] == current_;
    stamp_[i] = current_;
    return was;
  }

 private:
  std::vector<unsigned> stamp_;
  unsigned current_ = 1;
};

}  // namespace autocage
