#include "core/geometry.h"

#include <gtest/gtest.h>

#include <random>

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
  EXPECT_NEAR(triangle_triangle_distance_sq(A, B, C, Vec3(0.5, -1, 1), Vec3(0.5, 1, 1),
                                            Vec3(0.5, 0, 3)),
              1.0, 1e-12);
  // One inside the other, coplanar.
  EXPECT_TRUE(triangles_intersect(A, B, C, Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0), Vec3(0.1, 0.2, 0)));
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

}  // namespace
}  // namespace autocage
