// Check 4 (docs/cage-quality.md): no two cage triangles meet beyond what they share, and no face
// is degenerate. Candidate face pairs come from a BVH over the cage. Pairs with no common vertex
// must not meet at all. Pairs sharing one vertex v meet beyond v exactly when their corner cones
// at v share a direction (both triangles are convex and coincide with their cones near v), which
// is a test on the line where their planes cross. Pairs sharing an edge can only meet beyond it
// when they are coplanar on the same side (a fold). A degenerate face (a repeated vertex, or a
// height below kFlat of its longest edge) is counted as such and paired with nothing: its plane
// and cones are not to be trusted.
#include "core/check_intersection.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/check_internal.h"
#include "core/geometry.h"

namespace autocage::cage_check {

namespace {

// Relative tolerances. A face is degenerate when its height is below kFlat times its longest
// edge; two directions are parallel when the sine between them is below kFlat.
constexpr double kFlat = 1e-12;
// Below this sine the planes of two triangles sharing a vertex are treated as one plane.
constexpr double kCoplanarSine = 1e-9;

// Is direction w in the closed cone {s e1 + t e2 : s, t >= 0}, n = e1 x e2 (w in that plane)?
bool in_cone(const Vec3& w, const Vec3& e1, const Vec3& e2, const Vec3& n) {
  const double scale = w.norm() * n.norm();
  return e1.cross(w).dot(n) >= -kFlat * scale * e1.norm() &&
         w.cross(e2).dot(n) >= -kFlat * scale * e2.norm();
}

// Triangles (v, a, b) and (v, c, d), sharing only v: do they meet anywhere but at v?
bool corners_overlap(const Vec3& v, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 e1 = a - v, e2 = b - v, f1 = c - v, f2 = d - v;
  const Vec3 n1 = e1.cross(e2), n2 = f1.cross(f2);
  Vec3 u = n1.normalized().cross(n2.normalized());
  const double sine = u.norm();
  if (sine > kCoplanarSine) {
    // The triangles can only share directions along the line where their planes cross.
    u /= sine;
    return (in_cone(u, e1, e2, n1) && in_cone(u, f1, f2, n2)) ||
           (in_cone(-u, e1, e2, n1) && in_cone(-u, f1, f2, n2));
  }
  // One plane: two convex cones (< 180 degrees) overlap iff a side of one lies in the other.
  return in_cone(f1, e1, e2, n1) || in_cone(f2, e1, e2, n1) || in_cone(e1, f1, f2, n2) ||
         in_cone(e2, f1, f2, n2);
}

// Triangles (p, q, c) and (p, q, d) sharing edge pq: they meet beyond it only when folded flat
// onto each other (coplanar, c and d on the same side of pq).
bool edge_fold(const Vec3& p, const Vec3& q, const Vec3& c, const Vec3& d) {
  const Vec3 e = (q - p).normalized();
  const Vec3 uc = (c - p) - e * e.dot(c - p), ud = (d - p) - e * e.dot(d - p);
  return uc.cross(ud).norm() <= kFlat * uc.norm() * ud.norm() && uc.dot(ud) > 0;
}

}  // namespace

bool is_degenerate(const Mesh& mesh, const Tri& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return true;
  const Vec3 &a = mesh.V[t[0]], &b = mesh.V[t[1]], &c = mesh.V[t[2]];
  const double longest_sq =
      std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest_sq == 0 || (b - a).cross(c - a).norm() <= kFlat * longest_sq;
}

bool faces_intersect(const Mesh& mesh, int f, int g) {
  const Tri &s = mesh.F[f], &t = mesh.F[g];
  assert(!is_degenerate(mesh, s) && !is_degenerate(mesh, t));
  int shared = 0, si[3], ti[3];  // positions of the shared vertices in s and t
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (s[i] == t[j]) {
        si[shared] = i;
        ti[shared] = j;
        ++shared;
      }
    }
  }
  assert(shared <= 3);
  const auto& V = mesh.V;
  if (shared == 0) return triangles_intersect(V[s[0]], V[s[1]], V[s[2]], V[t[0]], V[t[1]], V[t[2]]);
  if (shared == 1) {
    const int i = si[0], j = ti[0];
    return corners_overlap(V[s[i]], V[s[(i + 1) % 3]], V[s[(i + 2) % 3]], V[t[(j + 1) % 3]],
                           V[t[(j + 2) % 3]]);
  }
  if (shared == 2) {
    const int c = 3 - si[0] - si[1], d = 3 - ti[0] - ti[1];
    return edge_fold(V[s[si[0]]], V[s[si[1]]], V[s[c]], V[t[d]]);
  }
  return true;  // the same three vertices: the faces coincide
}

void measure_self_intersection(const Mesh& cage, const TriangleBvh& cage_bvh, CageCheck& out) {
  assert(&cage_bvh.mesh() == &cage);
  const int nf = static_cast<int>(cage.F.size());
  std::vector<char> degenerate(nf);
  for (int f = 0; f < nf; ++f) degenerate[f] = is_degenerate(cage, cage.F[f]);
  out.degenerate_faces = static_cast<int>(std::count(degenerate.begin(), degenerate.end(), 1));
  std::vector<int> pairs(nf, 0);  // by the pair's lower face: integer sums, the same on any threads
#pragma omp parallel for schedule(dynamic, 16) if (nf > kParallelMin / 16)
  for (int f = 0; f < nf; ++f) {
    if (degenerate[f]) continue;
    cage_bvh.for_each_near(face_box(cage, f), 0, [&](int g) {
      if (g > f && !degenerate[g] && faces_intersect(cage, f, g)) ++pairs[f];
      return true;
    });
  }
  out.intersecting_pairs = std::accumulate(pairs.begin(), pairs.end(), 0);
}

}  // namespace autocage::cage_check
