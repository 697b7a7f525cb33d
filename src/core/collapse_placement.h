// The placement of a progressive-hull edge collapse (Sander, Gu, Gortler, Hoppe, Snyder 2000):
// collapsing edge (u, v) to a point w replaces the faces around u and v by a fan around w, and if
// w lies on the outer side of the plane of every replaced face the new fan encloses the old
// surface. Among such w, the one adding the least volume is a linear program in three variables:
// the volume is linear in w (its gradient g is the vector area of the fan's boundary), the
// constraints are half-spaces. Its answer is defined as what trying every plane triple gives
// (ties to the point nearest the edge's midpoint); solve_collapse_placement() finds that same
// answer, bit for bit, from a few triples.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "core/mesh.h"

namespace autocage {

/// A face's plane: the points x with n . x = d; outside is n . x > d.
struct PlacementPlane {
  Vec3 n;    // unit outward normal
  double d;  // n . x = d on the plane
};

/// Planes that coincide to within 1e-9 `scale` and 1e-10 of a turn, which are kept once.
inline bool same_plane(const PlacementPlane& a, const PlacementPlane& b, double scale) {
  return std::abs(a.d - b.d) < 1e-9 * scale && a.n.dot(b.n) > 1 - 1e-10;
}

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

/// The program of collapsing edge (u, v) of a mesh with positions V and faces F: the planes of the
/// faces `around` u or v (those with a plane: plane_of(f) gives a face's plane or nullptr for a
/// degenerate one; near duplicates, within 1e-9 scale and 1e-10 of a turn, kept once) with the
/// face each came from, the volume gradient g of the new fan in w, and the old star's volume part,
/// all about the edge's midpoint `mid` (far from the origin the terms would otherwise be huge and
/// their difference lost to rounding). `shared`: the two faces on the edge; `scale`: the mesh's
/// size.
template <class PlaneOf>
void collapse_program(const std::vector<Vec3>& V, const std::vector<Tri>& F,
                      const std::vector<int>& around, const int (&shared)[2], int u, int v,
                      const Vec3& mid, double scale, PlaneOf&& plane_of,
                      std::vector<PlacementPlane>& planes, std::vector<int>& plane_faces, Vec3& g,
                      double& old_volume_part) {
  planes.clear();
  plane_faces.clear();
  g = Vec3::Zero();  // sum over the new fan of (a x b) / 6
  old_volume_part = 0;
  for (int f : around) {
    const Tri& t = F[f];
    const Vec3 &a = V[t[0]], &b = V[t[1]], &c = V[t[2]];
    if (const PlacementPlane* plane = plane_of(f)) {
      bool duplicate = false;
      for (const PlacementPlane& p : planes) {
        if (same_plane(p, *plane, scale)) {
          duplicate = true;
          break;
        }
      }
      if (!duplicate) {
        planes.push_back(*plane);
        plane_faces.push_back(f);
      }
    }
    const Vec3 am = a - mid, bm = b - mid, cm = c - mid;
    old_volume_part += am.dot(bm.cross(cm)) / 6.0;
    if (f == shared[0] || f == shared[1]) continue;
    // The face survives with u or v replaced by w: volume term (w, p, q) = w . (p x q) / 6, with
    // p and q the corners after w's in the face's order.
    if (t[0] == u || t[0] == v) {
      g += bm.cross(cm) / 6.0;
    } else if (t[1] == u || t[1] == v) {
      g += cm.cross(am) / 6.0;
    } else {
      g += am.cross(bm) / 6.0;
    }
  }
}

/// The progressive hull's placement for collapsing edge (u, v) of a closed, manifold, outward mesh
/// (V, F): the point outside the plane of every face of `around` (the faces around u or v;
/// `shared`: the two on the edge) that adds the least volume, within 4 edge lengths of the
/// edge's midpoint, so that the new fan encloses the old star. `scale`: the mesh's size (its bbox
/// diagonal). False if no point is outside every plane.
bool hull_collapse_point(const std::vector<Vec3>& V, const std::vector<Tri>& F,
                         const std::vector<int>& around, const int (&shared)[2], int u, int v,
                         double scale, Vec3* w);

}  // namespace autocage
