// Check 5 (docs/cage-quality.md): no cage triangle within the clearance of a model triangle, and
// the exact smallest distance between the surfaces. It starts from an upper bound on that
// distance, the least distance from a point of the cage to the model (which the distance search
// cage->model finds on its way): a closer pair of triangles lies within the bound of each other.
// So a cage face that the BVH's plane-pruned proximity test finds farther than the bound from all
// of the model needs no search: most of them. The others take exact triangle-triangle distances
// to the model triangles near them (whole BVH nodes beyond the face's plane or slab by more than
// the bound are skipped), but for those that planes through the face and its edges prove farther
// than the best so far.
#include "core/check_contact.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "core/check_internal.h"
#include "core/geometry.h"

namespace autocage::cage_check {

double measure_contact(const Mesh& cage, const TriangleBvh& model_bvh, double bound,
                       double clearance, double slack, CageCheck& out) {
  const Mesh& model = model_bvh.mesh();
  const int nf = static_cast<int>(cage.F.size());
  std::vector<double> face_min(nf, kInf);  // by cage face: its exact distance, if within radius
  const double radius = std::max(bound, clearance);
  if (!model.F.empty()) {
#pragma omp parallel for schedule(dynamic, 4) if (nf > kParallelMin / 64)
    for (int f = 0; f < nf; ++f) {
      const Tri& t = cage.F[f];
      const Vec3 &a = cage.V[t[0]], &b = cage.V[t[1]], &c = cage.V[t[2]];
      // Most faces are farther than the radius from all of the model (one of them is at the best
      // distance found): the BVH's own test says so with plane bounds on whole nodes, far sooner
      // than the search below, which would visit every model triangle in the face's grown box.
      if (!model_bvh.triangle_within(a, b, c, radius + slack)) continue;
      // Model triangles entirely farther than the best distance from the face's plane, on one
      // side, cannot be closer: most candidates of a tight cage go that way, before any exact test.
      // Nor can those entirely beyond one of the planes through an edge, square to the face, by
      // more than that: the ones where the face's plane cuts the model beside the face.
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() > 0) n.normalize();  // a degenerate face prunes nothing
      const Vec3* corner[3] = {&a, &b, &c};
      Vec3 side[3];  // outward in the face's plane, square to each edge
      for (int k = 0; k < 3; ++k) {
        side[k] = (*corner[(k + 1) % 3] - *corner[k]).cross(n);
        if (side[k].norm() > 0) side[k].normalize();
      }
      double best_sq = radius * radius, best = radius;
      bool found = false;
      model_bvh.for_each_near_triangle(a, b, c, radius, [&](int g) {
        const Tri& s = model.F[g];
        const Vec3 &p0 = model.V[s[0]], &p1 = model.V[s[1]], &p2 = model.V[s[2]];
        const double h0 = n.dot(p0 - a), h1 = n.dot(p1 - a), h2 = n.dot(p2 - a);
        // (With slack: rounding must not prune a triangle the exact test calls touching.)
        const double reach = best + slack;
        if (std::min({h0, h1, h2}) > reach || std::max({h0, h1, h2}) < -reach) return true;
        for (int k = 0; k < 3; ++k) {
          const Vec3& m = side[k];
          const Vec3& o = *corner[k];
          if (m.dot(p0 - o) > reach && m.dot(p1 - o) > reach && m.dot(p2 - o) > reach) return true;
        }
        const double d_sq = triangle_triangle_distance_sq(a, b, c, p0, p1, p2);
        if (d_sq <= best_sq) {
          found = true;
          best_sq = d_sq;
          best = std::sqrt(d_sq);
        }
        return !(found && best_sq == 0);  // nothing is closer than touching
      });
      if (found) face_min[f] = best;
    }
  }
  out.contact_faces = 0;
  for (int f = 0; f < nf; ++f) out.contact_faces += face_min[f] <= clearance;
  const double surface_min =
      face_min.empty() ? kInf : *std::min_element(face_min.begin(), face_min.end());
  assert(surface_min == kInf || surface_min <= radius);
  return surface_min;
}

}  // namespace autocage::cage_check
