#include "core/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace autocage {
namespace {

const Vec3 A(0, 0, 0), B(1, 0, 0), C(0, 1, 0);

TEST(Geometry, ClosestPointRegions) {
  EXPECT_TRUE(closest_point_on_triangle(Vec3(0.2, 0.2, 1), A, B, C).isApprox(Vec3(0.2, 0.2, 0)));
  EXPECT_TRUE(closest_point_on_triangle(Vec3(-1, -1, 0), A, B, C).isApprox(A));
  EXPECT_TRUE(closest_point_on_triangle(Vec3(0.5, -1, 0), A, B, C).isApprox(Vec3(0.5, 0, 0)));
  EXPECT_NEAR(point_triangle_distance_sq(Vec3(1, 1, 0), A, B, C), 0.5, 1e-12);
}

TEST(Geometry, ClosestPointMatchesDenseSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    Vec3 p(u(rng), u(rng), u(rng));
    double exact = point_triangle_distance_sq(p, a, b, c);
    double sampled = 1e300;
    const int n = 200;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        sampled = std::min(sampled, (q - p).squaredNorm());
      }
    }
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_NEAR(std::sqrt(exact), std::sqrt(sampled), 0.03);
  }
}

TEST(Geometry, SegmentTriangle) {
  EXPECT_TRUE(segment_intersects_triangle(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), A, B, C));
  EXPECT_FALSE(segment_intersects_triangle(Vec3(0.8, 0.8, -1), Vec3(0.8, 0.8, 1), A, B, C));
  EXPECT_FALSE(segment_intersects_triangle(Vec3(0.2, 0.2, 0.1), Vec3(0.2, 0.2, 1), A, B, C));
  // Touching counts: an endpoint on the triangle, or crossing through an edge.
  EXPECT_TRUE(segment_intersects_triangle(Vec3(0.2, 0.2, 0), Vec3(0.2, 0.2, 1), A, B, C));
  EXPECT_TRUE(segment_intersects_triangle(Vec3(0.5, 0, -1), Vec3(0.5, 0, 1), A, B, C));
  // Coplanar overlap.
  EXPECT_TRUE(segment_intersects_triangle(Vec3(-1, 0.2, 0), Vec3(2, 0.2, 0), A, B, C));
  EXPECT_FALSE(segment_intersects_triangle(Vec3(-1, 2, 0), Vec3(2, 2, 0), A, B, C));
}

TEST(Geometry, TriangleTriangle) {
  // Crossing through the middle.
  EXPECT_TRUE(triangles_intersect(A, B, C, Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(2, 2, 0.5)));
  // Parallel and apart.
  const Vec3 up(0, 0, 0.5);
  EXPECT_FALSE(triangles_intersect(A, B, C, A + up, B + up, C + up));
  EXPECT_NEAR(triangle_triangle_distance_sq(A, B, C, A + up, B + up, C + up), 0.25, 1e-12);
  // Edge-edge closest pair.
  EXPECT_NEAR(
      triangle_triangle_distance_sq(A, B, C, Vec3(0.5, -1, 1), Vec3(0.5, 1, 1), Vec3(0.5, 0, 3)),
      1.0, 1e-12);
  // One inside the other, coplanar.
  EXPECT_TRUE(
      triangles_intersect(A, B, C, Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0), Vec3(0.1, 0.2, 0)));
}

// triangles_within as first written: both separating planes, then every vertex-face and
// edge-edge distance, then the crossing test. The fast version skips work only where the answer
// is certain, so it must agree with this on every input, borderline radii included.
bool reference_within(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                      const Vec3& b1, const Vec3& b2, double r) {
  auto beyond = [r](const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0, const Vec3& q1,
                    const Vec3& q2) {
    const Vec3 n = (p1 - p0).cross(p2 - p0);
    const double len = n.norm();
    if (!(len > 0)) return false;
    const double d0 = n.dot(q0 - p0), d1 = n.dot(q1 - p0), d2 = n.dot(q2 - p0);
    const double rl = r * len;
    return (d0 > rl && d1 > rl && d2 > rl) || (d0 < -rl && d1 < -rl && d2 < -rl);
  };
  if (beyond(a0, a1, a2, b0, b1, b2) || beyond(b0, b1, b2, a0, a1, a2)) return false;
  const double r2 = r * r;
  const Vec3* A[3] = {&a0, &a1, &a2};
  const Vec3* B[3] = {&b0, &b1, &b2};
  for (int i = 0; i < 3; ++i) {
    if (point_triangle_distance_sq(*A[i], b0, b1, b2) <= r2) return true;
    if (point_triangle_distance_sq(*B[i], a0, a1, a2) <= r2) return true;
    for (int j = 0; j < 3; ++j) {
      if (segment_segment_distance_sq(*A[i], *A[(i + 1) % 3], *B[j], *B[(j + 1) % 3]) <= r2) {
        return true;
      }
    }
  }
  return triangles_intersect(a0, a1, a2, b0, b1, b2);
}

// Pairs of the kinds where a shortcut could go wrong: near-touching (vertex-face and edge-edge),
// coplanar, parallel edges, slivers, grazing crossings, a small triangle beside a large one, far
// from the origin.
std::array<Vec3, 6> adversarial_pair(std::mt19937_64& rng, int kind) {
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  auto point = [&](double s) { return Vec3(s * u(rng), s * u(rng), s * u(rng)); };
  std::array<Vec3, 6> t;
  for (Vec3& p : t) p = point(1);
  switch (kind % 7) {
    case 0: {  // a vertex of B just off A's face, B leaning away
      const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
      const double h = std::pow(10.0, -12 * unit(rng));
      t[3] = t[0] + 0.3 * (t[1] - t[0]) + 0.3 * (t[2] - t[0]) + h * n;
      t[4] = t[3] + point(1) + n;
      t[5] = t[3] + point(1) + n;
      break;
    }
    case 1: {  // an edge of B just across an edge of A
      const Vec3 e = t[1] - t[0];
      const Vec3 d = e.cross(point(1)).normalized(), m = e.cross(d).normalized();
      const Vec3 q = t[0] + unit(rng) * e + std::pow(10.0, -12 * unit(rng)) * m;
      t[3] = q - d;
      t[4] = q + d;
      t[5] = q + m + point(0.3);
      break;
    }
    case 2:  // coplanar, overlapping or apart within the plane
      for (Vec3& p : t) p.z() = 0;
      break;
    case 3: {  // an edge of B parallel to an edge of A
      const Vec3 e = t[1] - t[0], off = point(0.1);
      t[3] = t[0] + 1.5 * unit(rng) * e + off;
      t[4] = t[0] + 1.5 * unit(rng) * e + off;
      break;
    }
    case 4:  // B a sliver: its third vertex almost on its first edge
      t[5] = t[3] + unit(rng) * (t[4] - t[3]) + point(std::pow(10.0, -2 - 12 * unit(rng)));
      break;
    case 5: {  // an edge of A crossing B's plane at a tiny slope, near the line of an edge of B,
               // where the crossing test's dead zones can say yes on a pair that is apart
      for (int i = 3; i < 6; ++i) t[i].z() = 0;
      const int k = 3 + static_cast<int>(rng() % 3);
      const Vec3 e = t[3 + (k - 2) % 3] - t[k];
      const Vec3 side = Vec3(-e.y(), e.x(), 0).normalized();
      const double sign = rng() % 2 ? 1 : -1;
      const Vec3 x = t[k] + (3 * unit(rng) - 1) * e + sign * std::pow(10.0, -14 * unit(rng)) * side;
      Vec3 d(u(rng), u(rng), 0);
      d = d.normalized() + Vec3(0, 0, sign * std::pow(10.0, -6 - 9 * unit(rng)));
      t[0] = x - (0.01 + unit(rng)) * d;
      t[1] = x + (0.01 + unit(rng)) * d;
      t[2] = t[0] + point(1);
      if (rng() % 2) t[2].z() = t[0].z() + sign * std::pow(10.0, -14 * unit(rng));  // A flat too
      break;
    }
    default: {  // B small, beside a large A
      const Vec3 c = t[0] + 0.5 * unit(rng) * (t[1] - t[0]) + 0.5 * unit(rng) * (t[2] - t[0]);
      const double s = std::pow(10.0, -1 - 3 * unit(rng));
      for (int i = 3; i < 6; ++i) t[i] = c + point(0.05) * unit(rng) + point(s);
      break;
    }
  }
  if (rng() % 3 == 0) {
    for (Vec3& p : t) p += Vec3(1e4, -1e4, 1e4);
  }
  return t;
}

TEST(Geometry, TrianglesWithinAgreesWithReferenceAtBorderlineRadii) {
  std::mt19937_64 rng(11);
  int checked = 0, within = 0;
  for (int trial = 0; trial < 14000; ++trial) {
    const std::array<Vec3, 6> t = adversarial_pair(rng, trial);
    const double d = std::sqrt(triangle_triangle_distance_sq(t[0], t[1], t[2], t[3], t[4], t[5]));
    for (double scale : {1.0, 1 + 1e-12, 1 - 1e-12, 1 + 1e-9, 1 - 1e-9, 1 + 1e-6, 1 - 1e-6, 2.0}) {
      const double r = d * scale;
      for (int order = 0; order < 2; ++order) {
        const int a = 3 * order, b = 3 - a;
        const bool fast = triangles_within(t[a], t[a + 1], t[a + 2], t[b], t[b + 1], t[b + 2], r);
        ASSERT_EQ(fast, reference_within(t[a], t[a + 1], t[a + 2], t[b], t[b + 1], t[b + 2], r))
            << "kind " << trial % 7 << " trial " << trial << " r = d * " << scale;
        ++checked;
        within += fast;
      }
    }
    // Zero radius and the next doubles either side of the distance.
    for (double r : {0.0, std::nextafter(d, 0.0), std::nextafter(d, 1.0)}) {
      EXPECT_EQ(triangles_within(t[0], t[1], t[2], t[3], t[4], t[5], r),
                reference_within(t[0], t[1], t[2], t[3], t[4], t[5], r));
    }
  }
  // Both answers occur often, so the comparison is not vacuous.
  EXPECT_GT(within, checked / 5);
  EXPECT_LT(within, checked * 4 / 5);
}

// Pairs lying far apart whose edges run within rounding of the other's plane: the edge tests
// read signs in their dead zones there and used to report a meeting.
TEST(Geometry, GrazingPairsFarApartDoNotMeet) {
  // Nearly coplanar and about 1 apart within the plane; the second triangle's edges cross the
  // first's plane at slopes near 1e-11.
  const Vec3 a0(-0.33048041663611394, 0.51602035902420074, 0),
      a1(-0.37506723196210723, -0.80317269700300997, 0),
      a2(0.20887936613091318, 0.94658901712368082, 0);
  const Vec3 b0(-1.0920797711603916, -3.1146003112073197, -7.4413992181832285e-12),
      b1(-0.78127719242487959, -1.8080947940272587, 9.6944278780679421e-12),
      b2(-0.080604534247467274, -2.1347471025170011, -2.6916008077827223e-09);
  // Two faces of a decimated cage, every vertex of the first 0.028 or more off the second's
  // plane, one edge of the second within rounding of the first's.
  const Vec3 c0(-2.128244044868655, 8.443052910750346, 0.60200430925657189),
      c1(-2.0525228873039167, 8.4474083555098254, 0.64933583827045127),
      c2(-1.9436932145682724, 8.5758802921799564, 0.38285880942197748);
  const Vec3 d0(-1.9528223762833907, 8.4593582264954179, 0.52610137178375327),
      d1(-1.9165458187045981, 8.5021822053855125, 0.4372756955015854),
      d2(-1.9663960742148612, 8.4962072698927162, 0.49889292874493446);
  const std::array<std::array<Vec3, 6>, 2> pairs = {
      {{a0, a1, a2, b0, b1, b2}, {c0, c1, c2, d0, d1, d2}}};
  for (const auto& t : pairs) {
    for (int swap = 0; swap < 2; ++swap) {
      const int a = 3 * swap, b = 3 - a;
      EXPECT_FALSE(triangles_intersect(t[a], t[a + 1], t[a + 2], t[b], t[b + 1], t[b + 2]));
      EXPECT_FALSE(mesh_faces_conflict({t.begin(), t.end()}, {a, a + 1, a + 2}, {b, b + 1, b + 2}));
      const double d = std::sqrt(
          triangle_triangle_distance_sq(t[a], t[a + 1], t[a + 2], t[b], t[b + 1], t[b + 2]));
      EXPECT_GT(d, 1e-3);
      for (double r : {0.0, 0.5 * d, d * (1 - 1e-6)}) {
        EXPECT_FALSE(triangles_within(t[a], t[a + 1], t[a + 2], t[b], t[b + 1], t[b + 2], r)) << r;
      }
      EXPECT_TRUE(
          triangles_within(t[a], t[a + 1], t[a + 2], t[b], t[b + 1], t[b + 2], d * (1 + 1e-6)));
    }
  }
}

TEST(Geometry, FacesSharingAVertexConflictOnlyWhereTheyMeetElsewhere) {
  // Face (0, 1, 2) in the plane z = 0, and faces sharing its vertex 0: folded away from it, lying
  // in its plane over it, and with the far edge piercing it. Either order of the pair.
  const std::vector<Vec3> V = {Vec3(0, 0, 0),       Vec3(1, 0, 0),        Vec3(0, 1, 0),
                               Vec3(1, 1, 1),       Vec3(-1, 1, 1),       Vec3(0.2, 0.6, 0),
                               Vec3(0.6, 0.2, 0),   Vec3(0.3, 0.3, 1),    Vec3(0.3, 0.3, -1),
                               Vec3(0.3, 0.3, 1e-3), Vec3(0.31, 0.3, 2e-3)};
  const Tri a = {0, 1, 2};
  struct Case {
    Tri b;
    bool conflict;
  };
  const Case cases[] = {
      {{0, 3, 4}, false},   // folded up, away from a
      {{0, 5, 6}, true},    // in a's plane, over a
      {{0, 7, 8}, true},    // the far edge pierces a
      {{0, 9, 10}, false},  // just above a, both far corners clearly on one side
  };
  for (const Case& c : cases) {
    EXPECT_EQ(mesh_faces_conflict(V, a, c.b), c.conflict) << c.b[1];
    EXPECT_EQ(mesh_faces_conflict(V, c.b, a), c.conflict) << c.b[1];
  }
}

TEST(Geometry, TrianglesWithinFollowsTheDistance) {
  // Away from rounding the answer is the distance's: within d (1 + 1e-6), not within d (1 - 1e-6).
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::array<Vec3, 6> t = adversarial_pair(rng, trial);
    const double d = std::sqrt(triangle_triangle_distance_sq(t[0], t[1], t[2], t[3], t[4], t[5]));
    if (!(d > 1e-6)) continue;  // touching or below what the offset coordinates resolve
    EXPECT_TRUE(triangles_within(t[0], t[1], t[2], t[3], t[4], t[5], d * (1 + 1e-6))) << trial;
    EXPECT_FALSE(triangles_within(t[0], t[1], t[2], t[3], t[4], t[5], d * (1 - 1e-6))) << trial;
  }
}

TEST(Geometry, TrianglesWithinAcrossSkewEdges) {
  // Closest pair edge-edge, at distance exactly 1 along z.
  const Vec3 p0(0.5, -1, 1), p1(0.5, 1, 1), p2(0.5, 0, 3);
  EXPECT_TRUE(triangles_within(A, B, C, p0, p1, p2, 1 + 1e-12));
  EXPECT_FALSE(triangles_within(A, B, C, p0, p1, p2, 1 - 1e-12));
  // B beside A's hypotenuse and tilted over it: at that radius neither plane separates them.
  const Vec3 q0(0.3, 0.9, 0.4), q2(0.9, 0.4, 0.3), q1(0.6, 0.6, 1.5);
  const double d = std::sqrt(triangle_triangle_distance_sq(A, B, C, q0, q1, q2));
  EXPECT_GT(d, 0.1);
  EXPECT_TRUE(triangles_within(A, B, C, q0, q1, q2, d * (1 + 1e-9)));
  EXPECT_FALSE(triangles_within(A, B, C, q0, q1, q2, d * (1 - 1e-9)));
}

TEST(Geometry, SolidAngleOfClosedSurfaceIsFourPi) {
  // A tetrahedron seen from inside sums to 4 pi, from outside to 0.
  const Vec3 v[4] = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  auto total = [&](const Vec3& p) {
    double s = 0;
    for (auto& t : f) s += solid_angle(p, v[t[0]], v[t[1]], v[t[2]]);
    return s;
  };
  EXPECT_NEAR(total(Vec3(0.1, 0.1, 0.1)), 4 * M_PI, 1e-9);
  EXPECT_NEAR(total(Vec3(2, 2, 2)), 0, 1e-9);
}

// The part of polygon `poly` on the side x[axis] * sign <= bound * sign... kept: Sutherland and
// Hodgman's clip by one plane of a box.
std::vector<Vec3> clipped(const std::vector<Vec3>& poly, int axis, double bound, double sign) {
  std::vector<Vec3> out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec3& p = poly[i];
    const Vec3& q = poly[(i + 1) % poly.size()];
    const double dp = sign * (bound - p[axis]), dq = sign * (bound - q[axis]);
    if (dp >= 0) out.push_back(p);
    if ((dp >= 0) != (dq >= 0)) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  return out;
}

// Does the triangle meet the box? Clipped by its six planes, something is left.
bool clip_meets(const Vec3& a, const Vec3& b, const Vec3& c, const Aabb& box) {
  std::vector<Vec3> poly = {a, b, c};
  for (int k = 0; k < 3 && !poly.empty(); ++k) {
    poly = clipped(poly, k, box.max[k], 1);
    if (!poly.empty()) poly = clipped(poly, k, box.min[k], -1);
  }
  return !poly.empty();
}

TEST(Geometry, TriangleMayMeetBoxAgreesWithClipping) {
  // Triangles of every size about a box, many of them beside a corner or an edge where their own
  // box overlaps it: the separating axes are exact for two convex shapes, so the test must say
  // apart exactly when the triangle is apart from the box grown a little, and meet when it meets
  // the box shrunk a little.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5), size(0.01, 2.0);
  Aabb box;
  box.extend(Vec3(-0.5, -0.3, -0.2));
  box.extend(Vec3(0.5, 0.3, 0.2));
  const double eps = 1e-6;
  Aabb grown = box, shrunk = box;
  grown.min -= Vec3::Constant(eps);
  grown.max += Vec3::Constant(eps);
  shrunk.min += Vec3::Constant(eps);
  shrunk.max -= Vec3::Constant(eps);
  int met = 0, apart = 0, apart_with_boxes_overlapping = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 centre(u(rng), u(rng), u(rng));
    const double s = size(rng);
    const Vec3 a = centre + s * Vec3(u(rng), u(rng), u(rng));
    const Vec3 b = centre + s * Vec3(u(rng), u(rng), u(rng));
    const Vec3 c = centre + s * Vec3(u(rng), u(rng), u(rng));
    const bool may = triangle_may_meet_box(a, b, c, box);
    if (clip_meets(a, b, c, shrunk)) {
      EXPECT_TRUE(may) << i;
      ++met;
    }
    if (!clip_meets(a, b, c, grown)) {
      EXPECT_FALSE(may) << i;
      ++apart;
      Aabb own;
      own.extend(a);
      own.extend(b);
      own.extend(c);
      if (box_box_distance_sq(own, box) == 0) ++apart_with_boxes_overlapping;
    }
  }
  EXPECT_GT(met, 1500);
  EXPECT_GT(apart_with_boxes_overlapping, 1000);
  EXPECT_GT(apart, apart_with_boxes_overlapping);
  // A sliver, a point and a triangle that is not finite may meet: never called apart wrongly.
  EXPECT_TRUE(triangle_may_meet_box(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), box));
  EXPECT_TRUE(triangle_may_meet_box(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0), box));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(triangle_may_meet_box(Vec3(nan, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), box));
}

// The nearest point of segment (s0, s1) to p.
Vec3 on_segment(const Vec3& p, const Vec3& s0, const Vec3& s1) {
  const Vec3 d = s1 - s0;
  const double l2 = d.squaredNorm();
  return s0 + (l2 > 0 ? std::clamp((p - s0).dot(d) / l2, 0.0, 1.0) : 0.0) * d;
}

TEST(Geometry, ClosestPointOnDegenerateAndThinTriangles) {
  // Triangles with two corners at one place, three on a line, or a sine down to 1e-12 at a
  // corner (models have them: welded edges, T-junctions mended). A triangle with no area is its
  // three edges: its closest point is their nearest, exactly. Any triangle's closest point is no
  // further than a point known to lie on it, here one at random coordinates, with p above it.
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> unit(0, 1), exponent(-12, -1);
  for (int i = 0; i < 50000; ++i) {
    const int kind = i % 5;
    Vec3 a(n(rng), n(rng), n(rng)), b(n(rng), n(rng), n(rng)), c(n(rng), n(rng), n(rng));
    if (kind == 0) b = a;
    if (kind == 1) c = b;
    if (kind == 2) c = a + n(rng) * (b - a);
    if (kind == 3) c = a + n(rng) * (b - a) + std::pow(10.0, exponent(rng)) * Vec3(n(rng), 0, 0);
    const double size = (b - a).norm() + (c - a).norm();
    if (kind <= 2) {
      const Vec3 p(n(rng), n(rng), n(rng));
      const double want =
          std::min({(on_segment(p, a, b) - p).norm(), (on_segment(p, b, c) - p).norm(),
                    (on_segment(p, c, a) - p).norm()});
      EXPECT_NEAR(std::sqrt(point_triangle_distance_sq(p, a, b, c)), want, 1e-12 * size) << i;
    }
    double v = unit(rng), w = unit(rng);
    if (v + w > 1) v = 1 - v, w = 1 - w;
    const Vec3 on = a + v * (b - a) + w * (c - a);
    Vec3 up = (b - a).cross(c - a);
    if (!(up.norm() > 0)) up = Vec3(n(rng), n(rng), n(rng));
    const Vec3 p = on + (0.01 * n(rng) / up.norm()) * up;
    EXPECT_LE(std::sqrt(point_triangle_distance_sq(p, a, b, c)), (p - on).norm() + 1e-9 * size)
        << i;
  }
}

}  // namespace
}  // namespace autocage
