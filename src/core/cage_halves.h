// Two halves of a cage that two decimators may change at once (decimate.h, decimate_to_model.h):
// the points below and above the median plane across the cage's longest side, less a band around
// the plane. A decimator kept to one half changes only faces whose vertices all lie inside it, so
// the faces either half changes lie at least the band's width from those the other changes:
// neither half's new faces can meet the other's, and each half's were tested against the rest of
// the cage as it stays.
#pragma once

#include <algorithm>
#include <array>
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

/// `most` collapses shared between the halves that have any left to make (`open`), the first
/// taking the odd one.
inline std::array<int, 2> share_collapses(int most, const std::array<bool, 2>& open) {
  return {open[0] ? (open[1] ? most - most / 2 : most) : 0,
          open[1] ? (open[0] ? most / 2 : most) : 0};
}

/// Makes up to `most` collapses in the two halves at once, a thread each, shared between the
/// halves that have any left to make (share_collapses): open(side) says whether a half has, and
/// collapse(side, count) makes up to count there, returning how many it made (none only when that
/// half has none left). Returns how many both made: none only when neither half has any left.
int collapse_in_halves(int most, const std::function<bool(int side)>& open,
                       const std::function<int(int side, int count)>& collapse);

}  // namespace autocage
