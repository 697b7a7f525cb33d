// Distance and intersection primitives. Closest point on a triangle follows Ericson, "Real-Time
// Collision Detection" (5.1.5, Voronoi regions); segment-segment distance is 5.1.9 of the same;
// segment-triangle uses orientation tests so that touching counts as meeting. triangles_within
// first looks for a separating axis (the separating axis theorem on the edges' cross products)
// along which the triangles lie further apart than r plus a rounding margin: then none of its
// distances can come out within r, and neither can its crossing test, which triangles_intersect
// makes with the same separating axes first.
#include "core/geometry.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace autocage {

namespace {

// The squared sine at a corner below which closest_point_on_triangle does not trust the face's
// coordinates alone.
constexpr double kThinTriangle = 1e-8;

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson's walk through the Voronoi regions of the corners, the edges and the face. A triangle
  // with an edge of length zero has no such regions: its closest point is its nearest edge's.
  auto nearest_edge = [&] {
    auto on_segment = [&](const Vec3& s0, const Vec3& s1) {
      const Vec3 d = s1 - s0;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((p - s0).dot(d) / l2, 0.0, 1.0) : 0.0;
      return Vec3(s0 + t * d);
    };
    Vec3 best = on_segment(a, b);
    for (const Vec3& q : {on_segment(b, c), on_segment(c, a)}) {
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    }
    return best;
  };
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;
    return den > 0 ? Vec3(a + (d1 / den) * ab) : nearest_edge();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    return den > 0 ? Vec3(a + (d2 / den) * ac) : nearest_edge();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    return den > 0 ? Vec3(b + ((d4 - d3) / den) * (c - b)) : nearest_edge();
  }
  // In exact arithmetic the sum is |ab x ac|^2, whatever p is. On a thin triangle the face's
  // coordinates may be far out (kept on the triangle) and its nearest edge may be nearer.
  const double sum = va + vb + vc;
  if (!(sum > 0)) return nearest_edge();
  double v = vb / sum, w = vc / sum;
  if (sum > kThinTriangle * ab.squaredNorm() * ac.squaredNorm()) return a + v * ab + w * ac;
  v = std::clamp(v, 0.0, 1.0);
  w = std::clamp(w, 0.0, 1.0 - v);
  const Vec3 inside = a + v * ab + w * ac, edge = nearest_edge();
  return (inside - p).squaredNorm() < (edge - p).squaredNorm() ? inside : edge;
}

double point_triangle_distance_sq(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return (closest_point_on_triangle(p, a, b, c) - p).squaredNorm();
}

double triangle_farthest_bound(const Vec3& a, const Vec3& b, const Vec3& c, double d, const Vec3& p,
                               const Vec3& q, const Vec3& r) {
  const Vec3 centre = (a + b + c) / 3;
  double corner_sq = 0, radius_sq = 0;
  for (const Vec3* x : {&a, &b, &c}) {
    corner_sq = std::max(corner_sq, point_triangle_distance_sq(*x, p, q, r));
    radius_sq = std::max(radius_sq, (*x - centre).squaredNorm());
  }
  return std::min(std::sqrt(corner_sq), d + std::sqrt(radius_sq));
}

double segment_segment_distance_sq(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-300;
  double s, t;
  if (a <= eps && e <= eps) return r.squaredNorm();
  if (a <= eps) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).squaredNorm();
}

namespace {

// orient3d(a, b, c, d): the sign of the volume of tetrahedron (a, b, c, d), with a relative dead
// zone treated as zero: det = ab . (ac x ad), zero when det^2 <= 1e-24 |ab|^2 |ac|^2 |ad|^2
// (|ab| |ac| |ad| compared squared to avoid square roots). Callers that share a, b (and c) hand
// in the differences, and the product of their squared lengths, computed once: the same
// operations in the same order as computing each from scratch, so the same signs.
inline int orient_sign(const Vec3& ab, const Vec3& ac, const Vec3& ad, double ab2_ac2) {
  const double det = ab.dot(ac.cross(ad));
  const double scale2 = ab2_ac2 * ad.squaredNorm();
  if (det * det <= 1e-24 * scale2) return 0;
  return det > 0 ? 1 : -1;
}

// The plane of triangle (a, b, c) for orient3d(a, b, c, x) on many x.
struct OrientPlane {
  const Vec3& a;
  Vec3 ab, ac;
  double ab2_ac2;
  OrientPlane(const Vec3& a, const Vec3& b, const Vec3& c)
      : a(a), ab(b - a), ac(c - a), ab2_ac2(ab.squaredNorm() * ac.squaredNorm()) {}
  int side(const Vec3& x) const { return orient_sign(ab, ac, x - a, ab2_ac2); }
};

// Coplanar case: does segment [p, q] meet triangle (a, b, c), all in one plane? Distance-based.
bool coplanar_segment_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                               const Vec3& c) {
  const double scale =
      std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (q - p).squaredNorm()});
  const double tol = 1e-20 * scale;
  if (point_triangle_distance_sq(p, a, b, c) <= tol) return true;
  if (point_triangle_distance_sq(q, a, b, c) <= tol) return true;
  return segment_segment_distance_sq(p, q, a, b) <= tol ||
         segment_segment_distance_sq(p, q, b, c) <= tol ||
         segment_segment_distance_sq(p, q, c, a) <= tol;
}

// segment_intersects_triangle with sp = orient3d(a, b, c, p) and sq = orient3d(a, b, c, q) given.
bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                            const Vec3& c, int sp, int sq) {
  if (sp == 0 && sq == 0) return coplanar_segment_triangle(p, q, a, b, c);
  if (sp == sq) return false;  // both strictly on one side
  // The segment crosses (or touches) the plane: it meets the triangle iff the crossing point is
  // inside, i.e. the three edge orientations around the segment agree (zeros allowed). These are
  // orient3d(p, q, a, b), orient3d(p, q, b, c), orient3d(p, q, c, a).
  const Vec3 pq = q - p, pa = a - p, pb = b - p, pc = c - p;
  const double pq2 = pq.squaredNorm(), pa2 = pa.squaredNorm(), pb2 = pb.squaredNorm(),
               pc2 = pc.squaredNorm();
  const int s1 = orient_sign(pq, pa, pb, pq2 * pa2), s2 = orient_sign(pq, pb, pc, pq2 * pb2),
            s3 = orient_sign(pq, pc, pa, pq2 * pc2);
  const bool has_pos = s1 > 0 || s2 > 0 || s3 > 0;
  const bool has_neg = s1 < 0 || s2 < 0 || s3 < 0;
  if (has_pos && has_neg) return false;
  if (!has_pos && !has_neg) {
    // Degenerate triangle collinear with the segment direction: fall back to distances.
    return coplanar_segment_triangle(p, q, a, b, c);
  }
  return true;
}

// Do the projections of triangles A and B on axis u lie further apart than reach |u|? A's
// vertices are given relative to a0 as (0, da1, da2), B's as db. B's first vertex within reach of
// A's span already says no, which is the usual answer.
inline bool apart_along(const Vec3& u, const Vec3& da1, const Vec3& da2, const Vec3 (&db)[3],
                        double reach) {
  const double p1 = u.dot(da1), p2 = u.dot(da2);
  const double reach_u = reach * u.norm();
  const double lo = std::min(std::min(0.0, p1), p2) - reach_u;
  const double hi = std::max(std::max(0.0, p1), p2) + reach_u;
  const double q0 = u.dot(db[0]);
  if (q0 > hi) return u.dot(db[1]) > hi && u.dot(db[2]) > hi;
  if (q0 < lo) return u.dot(db[1]) < lo && u.dot(db[2]) < lo;
  return false;
}

// The sum over x, y, z of the largest coordinate magnitude among the six corners: the scale that
// the rounding margins of the separating-axis tests are taken from.
double corner_magnitude(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                        const Vec3& b1, const Vec3& b2) {
  return a0.cwiseAbs()
      .cwiseMax(a1.cwiseAbs())
      .cwiseMax(a2.cwiseAbs())
      .cwiseMax(b0.cwiseAbs().cwiseMax(b1.cwiseAbs()).cwiseMax(b2.cwiseAbs()))
      .sum();
}

// Is there a separating axis along which the triangles lie further apart than reach? The axes
// are the nine edge cross products and, with `edge_normals`, first the in-plane normals of both
// triangles' edges (the planes themselves are tested by the callers). The order of the axes
// changes only how soon the loop stops; the projections are the same for every caller, so a pair
// one caller finds apart at some reach every caller finds apart at a smaller one.
bool apart_on_axes(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                   const Vec3& b2, double reach, bool edge_normals) {
  const Vec3 e[3] = {a1 - a0, a2 - a1, a0 - a2};
  const Vec3 f[3] = {b1 - b0, b2 - b1, b0 - b2};
  const Vec3 da2 = a2 - a0;
  const Vec3 db[3] = {b0 - a0, b1 - a0, b2 - a0};
  if (edge_normals) {
    const Vec3 na = e[0].cross(da2), nb = f[0].cross(b2 - b0);
    for (int i = 0; i < 3; ++i) {
      if (apart_along(na.cross(e[i]), e[0], da2, db, reach)) return true;
      if (apart_along(nb.cross(f[i]), e[0], da2, db, reach)) return true;
    }
  }
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      if (apart_along(e[i].cross(f[j]), e[0], da2, db, reach)) return true;
    }
  }
  return false;
}

// Is the closest point closest_point_on_triangle computes on triangle (p0, p1, p2), with
// unnormalised normal n, within margin / 10 of the triangle, for points of a pair whose bounding
// box has squared diagonal span2? Vertex and edge answers lie on the triangle but for the
// coordinates' rounding; an interior answer takes weights vb / sum and vc / sum (sum = |n|^2)
// whose rounding error is about 1e-14 l2max span^2 / |n|^2 (l2max: the longest squared edge),
// which moves the point by up to sqrt(l2max) times that. Checked with 1e-12 for headroom,
// squared to avoid roots; slivers and tiny triangles far from the other fail.
bool closest_point_is_sharp(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& n,
                            double span2, double margin) {
  const double l2 =
      std::max({(p1 - p0).squaredNorm(), (p2 - p1).squaredNorm(), (p0 - p2).squaredNorm()});
  const double n2 = n.squaredNorm();
  return 1e-24 * l2 * l2 * l2 * span2 * span2 < 1e-2 * margin * margin * n2 * n2;
}

}  // namespace

bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                 const Vec3& c) {
  const OrientPlane plane(a, b, c);
  return segment_meets_triangle(p, q, a, b, c, plane.side(p), plane.side(q));
}

bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                         const Vec3& b1, const Vec3& b2) {
  // Two triangles meet iff an edge of one meets the other (this covers the coplanar case too:
  // containment puts a vertex, hence its edges, inside the other triangle). Each vertex's side of
  // the other triangle's plane serves both its edges.
  const OrientPlane plane_b(b0, b1, b2);
  const int sa0 = plane_b.side(a0), sa1 = plane_b.side(a1), sa2 = plane_b.side(a2);
  const OrientPlane plane_a(a0, a1, a2);
  const int sb0 = plane_a.side(b0), sb1 = plane_a.side(b1), sb2 = plane_a.side(b2);
  // A triangle strictly on one side of the other's plane (signs beyond their dead zone are
  // certain) misses it. Otherwise an edge test near a plane reads signs inside the dead zones,
  // which say "touching" for pairs that may lie far apart (an edge nearly in the other's plane):
  // first look for an axis that separates the pair by more than the projections' rounding
  // (1e-16 relative, against a margin of 1e-9): the planes' edge normals and the edges' cross
  // products. Along any axis, projections apart mean triangles apart.
  if ((sa0 == sa1 && sa1 == sa2 && sa0 != 0) || (sb0 == sb1 && sb1 == sb2 && sb0 != 0)) {
    return false;
  }
  if (apart_on_axes(a0, a1, a2, b0, b1, b2, 1e-9 * corner_magnitude(a0, a1, a2, b0, b1, b2),
                    true)) {
    return false;
  }
  if (segment_meets_triangle(a0, a1, b0, b1, b2, sa0, sa1) ||
      segment_meets_triangle(a1, a2, b0, b1, b2, sa1, sa2) ||
      segment_meets_triangle(a2, a0, b0, b1, b2, sa2, sa0)) {
    return true;
  }
  return segment_meets_triangle(b0, b1, a0, a1, a2, sb0, sb1) ||
         segment_meets_triangle(b1, b2, a0, a1, a2, sb1, sb2) ||
         segment_meets_triangle(b2, b0, a0, a1, a2, sb2, sb0);
}

bool triangles_within(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                      const Vec3& b1, const Vec3& b2, double r) {
  // Cheap separating planes first: if one triangle lies wholly more than r beyond the other's
  // plane, they are further apart than r.
  auto beyond = [r](const Vec3& n, const Vec3& p0, const Vec3& q0, const Vec3& q1, const Vec3& q2) {
    const double len = n.norm();
    if (!(len > 0)) return false;
    const double d0 = n.dot(q0 - p0), d1 = n.dot(q1 - p0), d2 = n.dot(q2 - p0);
    const double rl = r * len;
    return (d0 > rl && d1 > rl && d2 > rl) || (d0 < -rl && d1 < -rl && d2 < -rl);
  };
  const Vec3 na = (a1 - a0).cross(a2 - a0), nb = (b1 - b0).cross(b2 - b0);
  if (beyond(na, a0, b0, b1, b2) || beyond(nb, b0, a0, a1, a2)) return false;
  const double margin = 1e-9 * (r + corner_magnitude(a0, a1, a2, b0, b1, b2));
  const double reach = r + margin;
  const double reach_sq = reach * reach;
  const Vec3* A[3] = {&a0, &a1, &a2};
  const Vec3* B[3] = {&b0, &b1, &b2};
  // Apart beyond reach along an axis, the triangles are truly further apart than r + margin / 2
  // (the projections' rounding is 1e-16 relative). If the closest points computed below lie on
  // the triangles up to margin / 10, none of the distances below can come out within r, and the
  // answer is the crossing test's alone, the test the full path ends with: triangles_intersect
  // finds the same axis apart (at its smaller reach) and says no.
  if (apart_on_axes(a0, a1, a2, b0, b1, b2, reach, false)) {
    Vec3 lo = a0, hi = a0;
    for (const Vec3* p : {&a1, &a2, &b0, &b1, &b2}) {
      lo = lo.cwiseMin(*p);
      hi = hi.cwiseMax(*p);
    }
    const double span2 = (hi - lo).squaredNorm();
    if (closest_point_is_sharp(a0, a1, a2, na, span2, margin) &&
        closest_point_is_sharp(b0, b1, b2, nb, span2, margin)) {
      return false;
    }
  }
  // Near pairs usually are within r at a vertex or an edge: stop at the first such pair, and
  // test for a crossing (the only other way to be within r) last.
  const double r2 = r * r;
  for (int i = 0; i < 3; ++i) {
    if (point_triangle_distance_sq(*A[i], b0, b1, b2) <= r2) return true;
    if (point_triangle_distance_sq(*B[i], a0, a1, a2) <= r2) return true;
  }
  // An edge pair whose boxes lie further apart than r needs no distance: the closest points the
  // distance takes lie on the segments (parameters clamped to [0, 1]), so within the boxes but
  // for rounding (1e-16 relative), which the margin (1e-9 relative) dwarfs; such a pair's
  // distance is certainly above r, and skipping it leaves the answer as it was.
  Vec3 a_lo[3], a_hi[3], b_lo[3], b_hi[3];
  for (int i = 0; i < 3; ++i) {
    a_lo[i] = A[i]->cwiseMin(*A[(i + 1) % 3]);
    a_hi[i] = A[i]->cwiseMax(*A[(i + 1) % 3]);
    b_lo[i] = B[i]->cwiseMin(*B[(i + 1) % 3]);
    b_hi[i] = B[i]->cwiseMax(*B[(i + 1) % 3]);
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vec3 gap = (a_lo[i] - b_hi[j]).cwiseMax(b_lo[j] - a_hi[i]).cwiseMax(0.0);
      if (gap.squaredNorm() > reach_sq) continue;
      if (segment_segment_distance_sq(*A[i], *A[(i + 1) % 3], *B[j], *B[(j + 1) % 3]) <= r2) {
        return true;
      }
    }
  }
  return triangles_intersect(a0, a1, a2, b0, b1, b2);
}

double triangle_triangle_distance_sq(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                                     const Vec3& b1, const Vec3& b2) {
  if (triangles_intersect(a0, a1, a2, b0, b1, b2)) return 0;
  // Disjoint: the closest pair is vertex-face or edge-edge.
  double d = point_triangle_distance_sq(a0, b0, b1, b2);
  d = std::min(d, point_triangle_distance_sq(a1, b0, b1, b2));
  d = std::min(d, point_triangle_distance_sq(a2, b0, b1, b2));
  d = std::min(d, point_triangle_distance_sq(b0, a0, a1, a2));
  d = std::min(d, point_triangle_distance_sq(b1, a0, a1, a2));
  d = std::min(d, point_triangle_distance_sq(b2, a0, a1, a2));
  const Vec3* A[3] = {&a0, &a1, &a2};
  const Vec3* B[3] = {&b0, &b1, &b2};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      d = std::min(d, segment_segment_distance_sq(*A[i], *A[(i + 1) % 3], *B[j], *B[(j + 1) % 3]));
    }
  }
  return d;
}

bool mesh_faces_conflict(const std::vector<Vec3>& V, const Tri& a, const Tri& b) {
  int shared[3];
  int n = 0;
  for (int i : a)
    for (int j : b)
      if (i == j) shared[n++] = i;
  if (n == 0) return triangles_intersect(V[a[0]], V[a[1]], V[a[2]], V[b[0]], V[b[1]], V[b[2]]);
  if (n == 1) {
    // Only the edges opposite the shared vertex can meet the other face away from that vertex.
    // When one face's far corners lie strictly on one side of the other's plane (signs beyond
    // their dead zone are certain), that face meets the plane at the shared vertex alone, and so
    // does every point of the other face: neither edge test can find anything but a touch read
    // inside a dead zone, and the pair is apart.
    auto far_edge = [&](const Tri& t) {
      const int k = t[0] == shared[0] ? 0 : t[1] == shared[0] ? 1 : 2;
      return std::pair<const Vec3&, const Vec3&>(V[t[(k + 1) % 3]], V[t[(k + 2) % 3]]);
    };
    const auto [a1, a2] = far_edge(a);
    const auto [b1, b2] = far_edge(b);
    const OrientPlane plane_a(V[a[0]], V[a[1]], V[a[2]]);
    const int sb1 = plane_a.side(b1), sb2 = plane_a.side(b2);
    if (sb1 == sb2 && sb1 != 0) return false;
    const OrientPlane plane_b(V[b[0]], V[b[1]], V[b[2]]);
    const int sa1 = plane_b.side(a1), sa2 = plane_b.side(a2);
    if (sa1 == sa2 && sa1 != 0) return false;
    return segment_meets_triangle(a1, a2, V[b[0]], V[b[1]], V[b[2]], sa1, sa2) ||
           segment_meets_triangle(b1, b2, V[a[0]], V[a[1]], V[a[2]], sb1, sb2);
  }
  if (n == 2) {
    const Vec3 na = (V[a[1]] - V[a[0]]).cross(V[a[2]] - V[a[0]]);
    const Vec3 nb = (V[b[1]] - V[b[0]]).cross(V[b[2]] - V[b[0]]);
    return na.dot(nb) < -0.985 * na.norm() * nb.norm();
  }
  return true;
}

double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = q - p, v = r - p;
    return std::atan2(u.cross(v).norm(), u.dot(v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

double mesh_min_angle(const Mesh& mesh) {
  double m = M_PI;
  for (const Tri& t : mesh.F) {
    m = std::min(m, triangle_min_angle(mesh.V[t[0]], mesh.V[t[1]], mesh.V[t[2]]));
  }
  return m;
}

double tetrahedron_volume(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& c) {
  return (a - o).dot((b - o).cross(c - o)) / 6.0;
}

bool point_in_tetrahedron(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                          const Vec3& d) {
  const double v = tetrahedron_volume(a, b, c, d);
  const double s0 = tetrahedron_volume(p, b, c, d), s1 = tetrahedron_volume(a, p, c, d),
               s2 = tetrahedron_volume(a, b, p, d), s3 = tetrahedron_volume(a, b, c, p);
  if (v < 0) return s0 <= 0 && s1 <= 0 && s2 <= 0 && s3 <= 0;
  return s0 >= 0 && s1 >= 0 && s2 >= 0 && s3 >= 0;
}

double solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ra = a - p, rb = b - p, rc = c - p;
  const double la = ra.norm(), lb = rb.norm(), lc = rc.norm();
  const double num = ra.dot(rb.cross(rc));
  const double den = la * lb * lc + ra.dot(rb) * lc + rb.dot(rc) * la + rc.dot(ra) * lb;
  return 2.0 * std::atan2(num, den);
}

double box_box_distance_sq(const Aabb& a, const Aabb& b) {
  const Vec3 gap = (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(0.0);
  return gap.squaredNorm();
}

double point_box_distance_sq(const Vec3& p, const Aabb& b) {
  const Vec3 gap = (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0);
  return gap.squaredNorm();
}

bool triangle_may_meet_box(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  // About the box's centre, where the box is [-h, h].
  const Vec3 centre = box.center(), h = 0.5 * (box.max - box.min);
  const Vec3 v[3] = {a - centre, b - centre, c - centre};
  // Every projection below is of coordinates up to `scale` on a unit axis (times the axis's
  // length): the margin covers their rounding many times over.
  const double scale =
      h.sum() + centre.cwiseAbs().sum() +
      std::max({v[0].cwiseAbs().sum(), v[1].cwiseAbs().sum(), v[2].cwiseAbs().sum()});
  if (!std::isfinite(scale)) return true;
  const double margin = 1e-9 * scale;
  // apart on `axis`: the triangle's projection lies beyond the box's, either side.
  auto apart = [&](const Vec3& axis) {
    const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
    const double r = h.dot(axis.cwiseAbs()) + margin * axis.cwiseAbs().sum();
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  for (int k = 0; k < 3; ++k) {
    if (apart(Vec3::Unit(k))) return false;
  }
  const Vec3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  if (apart(e[0].cross(e[1]))) return false;
  for (const Vec3& edge : e) {
    for (int k = 0; k < 3; ++k) {
      if (apart(Vec3::Unit(k).cross(edge))) return false;
    }
  }
  return true;
}

}  // namespace autocage
