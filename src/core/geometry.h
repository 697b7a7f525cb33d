// Exact-enough primitives on points, segments and triangles, used by collision detection and by
// validation. Distances are Euclidean; intersection tests count touching as intersecting.
#pragma once

#include "core/mesh.h"

namespace autocage {

/// Closest point to p on triangle (a, b, c); works for degenerate triangles.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
double point_triangle_distance_sq(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// No point of triangle (a, b, c) is further from a mesh than this, given its centroid's distance
/// `d` and the mesh triangle (p, q, r) nearest to the centroid: the smaller of d plus the
/// centroid's largest distance to a corner (the distance is 1-Lipschitz) and a corner's largest
/// distance to (p, q, r) (that distance is convex, and the mesh is no further than that triangle).
double triangle_farthest_bound(const Vec3& a, const Vec3& b, const Vec3& c, double d, const Vec3& p,
                               const Vec3& q, const Vec3& r);

/// Squared distance between segments [p0,p1] and [q0,q1].
double segment_segment_distance_sq(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

/// Does segment [p, q] meet triangle (a, b, c)? Touching counts; coplanar overlap counts.
bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                 const Vec3& c);

/// Do triangles (a0,a1,a2) and (b0,b1,b2) meet? Touching counts.
bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                         const Vec3& b1, const Vec3& b2);

/// Squared distance between two triangles (0 when they meet).
double triangle_triangle_distance_sq(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                                     const Vec3& b1, const Vec3& b2);

/// Do triangles a and b of a mesh with positions V overlap beyond the vertices they share?
/// Disjoint faces must not meet; faces sharing a vertex must not meet elsewhere; faces sharing an
/// edge must not fold onto each other (normals nearly opposite). Identical faces conflict.
bool mesh_faces_conflict(const std::vector<Vec3>& V, const Tri& a, const Tri& b);

/// Are the triangles within distance r of each other? Faster than the distance when they are not.
bool triangles_within(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                      const Vec3& b1, const Vec3& b2, double r);

/// The smallest triangle angle an edge collapse or a flip makes by default, in degrees. A cage's
/// coordinates degrade on slivers; at 6 degrees the cages are as tight as at 3, at 10 about 3 %
/// further from the model (bench/README.md).
constexpr double kMinAngleDeg = 6.0;

/// Smallest interior angle of triangle (a, b, c), in radians (0 for a degenerate triangle).
double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c);
/// Smallest interior angle over the mesh's triangles, in radians (pi for a mesh without faces).
double mesh_min_angle(const Mesh& mesh);

/// Solid angle of triangle (a, b, c) seen from p (Van Oosterom and Strackee), in [-2pi, 2pi].
double solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Signed volume of tetrahedron (o, a, b, c): positive when (a - o, b - o, c - o) is right-handed.
double tetrahedron_volume(const Vec3& o, const Vec3& a, const Vec3& b, const Vec3& c);
/// Is p in tetrahedron (a, b, c, d), boundary included? The four tetrahedra p makes with its faces
/// all have the sign of its volume (or are flat).
bool point_in_tetrahedron(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                          const Vec3& d);

/// Squared distance between two boxes (0 if they overlap).
double box_box_distance_sq(const Aabb& a, const Aabb& b);
double point_box_distance_sq(const Vec3& p, const Aabb& b);
/// May triangle (a, b, c) meet box b? False only when one of the 13 axes of the separating axis
/// test (the box's three, the triangle's normal, the nine crosses of their edges) keeps them
/// apart by more than a margin far above rounding; true for a triangle that is not finite.
bool triangle_may_meet_box(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box);

/// Is an angle of triangle (a, b, c) below the acute angle whose tangent is tan_min? (alpha < min,
/// both in [0, pi), is cos alpha > 0 and tan alpha < tan min: no inverse trigonometry.)
inline bool has_angle_below(const Vec3& a, const Vec3& b, const Vec3& c, double tan_min) {
  auto small = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 e = q - p, f = r - p;
    const double dot = e.dot(f);
    return dot > 0 && e.cross(f).norm() < tan_min * dot;
  };
  return small(a, b, c) || small(b, c, a) || small(c, a, b);
}

}  // namespace autocage
