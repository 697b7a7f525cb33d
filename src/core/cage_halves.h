// Two halves of a cage that two decimators may change at once (decimate.h, decimate_to_model.h):
// the points below and above the median plane across the cage's longest side, less a band around
// the plane. A decimator kept to one half changes only faces whose vertices all lie inside it, so
// the faces either half changes lie at least the band's width from those the other changes:
// neither half's new faces can meet the other's, and each half's were tested against the rest of
// the cage as it stays.
#pragma once

#include <algorithm>
#include <array>
#include <limits>
#include <vector>

#include "core/mesh.h"

namespace autocage {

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

}  // namespace autocage
