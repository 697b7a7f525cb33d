// Two halves of a cage that two decimators may change at once (decimate.h, decimate_to_model.h):
// the points below and above the median plane across the cage's longest side, less a band around
// the plane. A decimator kept to one half changes only faces whose vertices all lie inside it, so
// the faces either half changes lie at least the band's width from those the other changes:
// neither half's new faces can meet the other's, and each half's were tested against the rest of
// the cage as it stays.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <functional>
#include <limits>
#include <vector>

#include "core/mesh.h"

namespace autocage {

/// Cages of this many faces or more are decimated in two halves at once.
constexpr int kSplitFaces = 2000;
/// The band between the halves, relative to the cage's diagonal, where neither half changes a face.
constexpr double kSplitBand = 1e-3;
/// How much of its share of the collapses each half makes; the joined cage makes the rest.
constexpr double kSplitShare = 0.9;

/// Where a decimator may change the cage: the points strictly between lo and hi along one axis
/// (axis -1: everywhere).
struct Region {
  int axis = -1;
  double lo = 0, hi = 0;
  bool holds(const Vec3& p) const { return axis < 0 || (p[axis] > lo && p[axis] < hi); }
};

struct CageHalves {
  std::array<Region, 2> region;
  std::array<int, 2> inside = {0, 0};  // faces with every vertex inside each half
};

/// The halves of `cage` (at least one vertex) with a band `band` (relative to its diagonal)
/// between them.
inline CageHalves split_in_halves(const Mesh& cage, double band) {
  const Aabb box = bounding_box(cage.V);
  int axis = 0;
  box.extent().maxCoeff(&axis);
  std::vector<double> coords(cage.V.size());
  for (size_t i = 0; i < cage.V.size(); ++i) coords[i] = cage.V[i][axis];
  const size_t middle = coords.size() / 2;
  std::nth_element(coords.begin(), coords.begin() + middle, coords.end());
  const double split = coords[middle];
  const double gap = band * box.diagonal();
  const double inf = std::numeric_limits<double>::infinity();
  CageHalves h;
  h.region = {Region{axis, -inf, split - gap}, Region{axis, split + gap, inf}};
  for (const Tri& t : cage.F) {
    for (int side = 0; side < 2; ++side) {
      const Region& r = h.region[side];
      if (r.holds(cage.V[t[0]]) && r.holds(cage.V[t[1]]) && r.holds(cage.V[t[2]])) {
        ++h.inside[side];
      }
    }
  }
  return h;
}

/// The face counts the halves `h` of a cage of `n` faces stop at on the way to `faces`: each
/// removes kSplitShare of its share of the faces to remove, its share being that of the faces.
inline std::array<int, 2> half_stops(const CageHalves& h, int n, int faces) {
  std::array<int, 2> stop;
  for (int side = 0; side < 2; ++side) {
    const double share = static_cast<double>(h.inside[side]) / n;
    const int remove = static_cast<int>(kSplitShare * share * (n - faces));
    stop[side] = n - remove;
  }
  return stop;
}

/// The collapses a step may make, taken one at a time by the decimators that make them at once: a
/// decimator takes one before it tries an edge and gives it back when the edge does not collapse.
/// Together they make the step's count exactly, and neither waits at the step's end for the other
/// to finish a fixed share of it.
class StepCollapses {
 public:
  explicit StepCollapses(int count) : left_(count) {}
  bool take() {
    int left = left_.load(std::memory_order_relaxed);
    while (left > 0 && !left_.compare_exchange_weak(left, left - 1, std::memory_order_relaxed)) {
    }
    return left > 0;
  }
  void give_back() { left_.fetch_add(1, std::memory_order_relaxed); }

 private:
  std::atomic<int> left_;
};

/// Makes up to `most` collapses in the two halves at once, a thread each, from one StepCollapses
/// of `most`: open(side) says whether a half has any left to make, and collapse(side, step) makes
/// them there until it has none left or `step` has none, returning how many it made. Returns how
/// many both made: none only when neither half has any left. How the collapses fall between the
/// halves depends on the threads' speed; what each half makes in all, and in what order, does not.
int collapse_in_halves(int most, const std::function<bool(int side)>& open,
                       const std::function<int(int side, StepCollapses& step)>& collapse);

}  // namespace autocage
