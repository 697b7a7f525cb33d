#include "core/bvh.h"

#include <gtest/gtest.h>

#include <random>

#include "core/geometry.h"

namespace autocage {
namespace {

// A unit sphere: an octahedron subdivided and projected.
Mesh sphere(int levels) {
  Mesh m;
  m.V = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  m.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int i = 0; i < levels; ++i) m = subdivide_midpoint(m);
  for (Vec3& v : m.V) v.normalize();
  return m;
}

TEST(Bvh, ClosestPointMatchesBruteForce) {
  Mesh m = sphere(4);
  TriangleBvh bvh(m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    Vec3 p(u(rng), u(rng), u(rng));
    double brute = 1e300;
    for (const Tri& t : m.F) brute = std::min(brute, point_triangle_distance_sq(p, m.V[t[0]], m.V[t[1]], m.V[t[2]]));
    EXPECT_NEAR(bvh.closest_point(p).distance_sq, brute, 1e-12);
  }
}

TEST(Bvh, ProximityQueries) {
  Mesh m = sphere(3);
  TriangleBvh bvh(m);
  // A small triangle at radius 1.1 is 0.1 away (minus the polygonal sag), not within 0.05.
  const Vec3 a(1.1, 0, 0), b(1.1, 0.01, 0), c(1.1, 0, 0.01);
  EXPECT_FALSE(bvh.triangle_within(a, b, c, 0.05));
  EXPECT_TRUE(bvh.triangle_within(a, b, c, 0.2));
  EXPECT_FALSE(bvh.triangle_within(a, b, c, 0.0));
  // Crossing the surface.
  EXPECT_TRUE(bvh.triangle_within(Vec3(0.9, 0, 0), Vec3(1.1, 0.01, 0), Vec3(1.1, 0, 0.01), 0.0));
  EXPECT_TRUE(bvh.segment_hits(Vec3(0, 0, 0), Vec3(2, 0.1, 0.1)));
  EXPECT_FALSE(bvh.segment_hits(Vec3(0, 0, 0), Vec3(0.5, 0.1, 0.1)));
  EXPECT_TRUE(bvh.segment_within(Vec3(0, 0, 0), Vec3(0.95, 0, 0), 0.1));
  EXPECT_FALSE(bvh.segment_within(Vec3(0, 0, 0), Vec3(0.5, 0, 0), 0.1));
}

TEST(Bvh, InsideTestsAgree) {
  Mesh m = sphere(3);
  TriangleBvh bvh(m);
  const Vec3 dir = Vec3(0.31, 0.77, 0.56).normalized();
  EXPECT_EQ(bvh.count_ray_hits(Vec3(0.1, 0.2, -0.3), dir) % 2, 1);
  EXPECT_EQ(bvh.count_ray_hits(Vec3(1.2, 0.2, -0.3), dir) % 2, 0);
  EXPECT_NEAR(bvh.winding_number(Vec3(0.1, 0.2, -0.3)), 1.0, 1e-9);
  EXPECT_NEAR(bvh.winding_number(Vec3(1.2, 0.2, -0.3)), 0.0, 1e-9);
}

}  // namespace
}  // namespace autocage
