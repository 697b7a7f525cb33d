// The placement of a progressive-hull edge collapse (Sander, Gu, Gortler, Hoppe, Snyder 2000):
// collapsing edge (u, v) to a point w replaces the faces around u and v by a fan around w, and if
// w lies on the outer side of the plane of every replaced face the new fan encloses the old
// surface. Among such w, the one adding the least volume is a linear program in three variables:
// the volume is linear in w (its gradient g is the vector area of the fan's boundary), the
// constraints are half-spaces. Its answer is defined as what trying every plane triple gives
// (ties to the point nearest the edge's midpoint); solve_collapse_placement() finds that same
// answer, bit for bit, from a few triples.
#pragma once

#include <limits>
#include <vector>

#include "core/mesh.h"

namespace autocage {

/// A face's plane: the points x with n . x = d; outside is n . x > d.
struct PlacementPlane {
  Vec3 n;    // unit outward normal
  double d;  // n . x = d on the plane
};

struct CollapsePlacement {
  double cost = std::numeric_limits<double>::infinity();  // g . (w - mid)
  Vec3 w = Vec3::Zero();
  bool feasible = false;      // some point within reach is outside every plane
  bool every_triple = false;  // solve_collapse_placement() fell back to trying every triple
};

/// The least-cost point outside every plane (to a tolerance of 1e-9 scale), within 4 scale of
/// `mid`, among `fallbacks` and the points where three planes meet, tried in order; ties (within
/// 1e-12 scale^3) go to the point nearest `mid`. `g`: the volume gradient; `scale`: the edge's
/// length. This defines the answer.
CollapsePlacement enumerate_collapse_placement(const std::vector<PlacementPlane>& planes,
                                               const Vec3& g, const Vec3& mid, double scale,
                                               const Vec3 (&fallbacks)[3]);

/// enumerate_collapse_placement()'s answer, bit for bit, by a simplex walk to the optimal vertex
/// and a scan of the triples of the planes near it; it falls back to trying every triple where it
/// cannot prove the answer. `tight` is scratch space.
CollapsePlacement solve_collapse_placement(const std::vector<PlacementPlane>& planes, const Vec3& g,
                                           const Vec3& mid, double scale,
                                           const Vec3 (&fallbacks)[3], std::vector<size_t>& tight);

}  // namespace autocage
