#include "core/bvh.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <limits>
#include <random>

#include "core/geometry.h"
#include "test_meshes.h"

namespace autocage {
namespace {

TEST(Bvh, ClosestPointMatchesBruteForce) {
  Mesh m = test::make_octahedron_sphere(4);
  TriangleBvh bvh(m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    Vec3 p(u(rng), u(rng), u(rng));
    double brute = 1e300;
    for (const Tri& t : m.F)
      brute = std::min(brute, point_triangle_distance_sq(p, m.V[t[0]], m.V[t[1]], m.V[t[2]]));
    EXPECT_NEAR(bvh.closest_point(p).distance_sq, brute, 1e-12);
  }
}

TEST(Bvh, ProximityQueries) {
  Mesh m = test::make_octahedron_sphere(3);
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

// Checks triangle_within on `queries` against a brute-force loop over triangles_within, at the
// radii given and on either side of the true distance, where a shortcut that is not exact would
// show. Returns {hits, misses}.
std::pair<int, int> check_triangle_within(const Mesh& m,
                                          const std::vector<std::array<Vec3, 3>>& queries,
                                          const std::vector<double>& radii) {
  TriangleBvh bvh(m);
  int hits = 0, misses = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const auto& [a, b, c] = queries[i];
    double d2 = 1e300;
    for (const Tri& t : m.F)
      d2 = std::min(d2, triangle_triangle_distance_sq(a, b, c, m.V[t[0]], m.V[t[1]], m.V[t[2]]));
    const double d = std::sqrt(d2);
    std::vector<double> rs = radii;
    for (double f : {1 - 1e-6, 1 - 1e-9, 1 + 1e-9, 1 + 1e-6}) rs.push_back(f * d);
    for (double r : rs) {
      if (!(r > 0)) continue;
      bool expected = false;
      for (const Tri& t : m.F)
        expected = expected || triangles_within(a, b, c, m.V[t[0]], m.V[t[1]], m.V[t[2]], r);
      EXPECT_EQ(bvh.triangle_within(a, b, c, r), expected) << "query " << i << " r " << r;
      (expected ? hits : misses) += 1;
    }
  }
  return {hits, misses};
}

TEST(Bvh, TriangleWithinMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  {
    // Cage-like queries: small triangles near a sphere, half of them tangent to it.
    std::uniform_real_distribution<double> radius(0.95, 1.08), size(0.01, 0.3);
    std::vector<std::array<Vec3, 3>> queries;
    for (int i = 0; i < 300; ++i) {
      const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
      const Vec3 centre = radius(rng) * dir;
      Vec3 e1 = dir.unitOrthogonal(), e2 = dir.cross(e1);
      if (i % 2) e1 = Vec3(u(rng), u(rng), u(rng)), e2 = Vec3(u(rng), u(rng), u(rng));
      const double s = size(rng);
      auto corner = [&] { return Vec3(centre + s * (u(rng) * e1 + u(rng) * e2)); };
      queries.push_back({corner(), corner(), corner()});
    }
    const auto [hits, misses] =
        check_triangle_within(test::make_octahedron_sphere(3), queries, {0.005, 0.03});
    EXPECT_GT(hits, 200);
    EXPECT_GT(misses, 200);
  }
  {
    // Beside a flat patch, in or near its plane: the distance is across the query's edge.
    Mesh patch;
    for (int y = 0; y <= 4; ++y)
      for (int x = 0; x <= 4; ++x) patch.V.emplace_back(0.25 * x, 0.25 * y, 0);
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 4; ++x) {
        const int v = 5 * y + x;
        patch.F.push_back({v, v + 1, v + 6});
        patch.F.push_back({v, v + 6, v + 5});
      }
    }
    std::uniform_real_distribution<double> gap(0.001, 0.1), size(0.05, 0.4), angle(0, 2 * M_PI);
    std::vector<std::array<Vec3, 3>> queries;
    for (int i = 0; i < 200; ++i) {
      // A triangle with one edge along x = -gap, reaching away from the patch, turned about it.
      const double g = gap(rng), s = size(rng), y = 0.2 + 0.6 * (u(rng) + 1) / 2;
      const double z = i % 3 == 0 ? 0.0 : 0.01 * u(rng), tilt = i % 2 ? 0.0 : 0.3 * u(rng);
      const Vec3 a(-g, y, z), b(-g, y + s, z),
          c(-g - s * std::cos(tilt), y + 0.5 * s, z + s * std::sin(tilt));
      const Eigen::AngleAxisd turn(0.2 * u(rng), Vec3::UnitZ());
      const Vec3 pivot(0, 0.5, 0);
      auto place = [&](const Vec3& p) { return Vec3(pivot + turn * (p - pivot)); };
      queries.push_back({place(a), place(b), place(c)});
    }
    const auto [hits, misses] = check_triangle_within(patch, queries, {0.02});
    EXPECT_GT(hits, 200);
    EXPECT_GT(misses, 200);
  }
}

// A double cone of long thin triangles that all meet at its apexes (a fan of needles). A needle
// passing under a query crosses the query's slab far beside it while its corners lie on every side
// of the query's edge planes, so only the part of it within the slab can be judged: queries
// across the cone's surface and around its apexes, at the radii where an inexact judgement shows.
TEST(Bvh, NeedleFanQueriesAreAnsweredExactly) {
  constexpr int kNeedles = 1500;
  Mesh fan;
  fan.V = {Vec3(0, 0, -1), Vec3(0, 0, 1)};
  for (int k = 0; k < kNeedles; ++k) {
    const double phi = 2 * M_PI * k / kNeedles;
    fan.V.emplace_back(std::cos(phi), std::sin(phi), 0);
  }
  for (int k = 0; k < kNeedles; ++k) {
    const int p = 2 + k, q = 2 + (k + 1) % kNeedles;
    fan.F.push_back({0, q, p});
    fan.F.push_back({1, p, q});
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), along(0, 1), height(0, 0.03), size(0.02, 0.2);
  std::vector<std::array<Vec3, 3>> queries;
  for (int i = 0; i < 160; ++i) {
    // A point of the upper cone (its outward normal is (cos, sin, 1) / sqrt 2), or near an apex.
    const double phi = M_PI * u(rng), t = i % 4 == 0 ? 0.02 * along(rng) : along(rng);
    const Vec3 n = Vec3(std::cos(phi), std::sin(phi), 1).normalized();
    const Vec3 centre = Vec3((1 - t) * std::cos(phi), (1 - t) * std::sin(phi), t) + height(rng) * n;
    // Tilted by up to 45 degrees from the tangent plane, so that needles cross its slab.
    Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    const double s = size(rng), tilt = u(rng);
    auto corner = [&] {
      const double x = u(rng), y = u(rng);
      return Vec3(centre + s * (x * e1 + y * e2 + tilt * x * n));
    };
    queries.push_back({corner(), corner(), corner()});
  }
  const auto [hits, misses] = check_triangle_within(fan, queries, {0.005, 0.02});
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 200);
}

// Queries hovering over a real model's surface, as a cage's faces do: nearly parallel to it, a
// little above or below the radius. Here the nodes' slabs (not their boxes) decide most of the
// pruning, and an answer that is not exact would show on either side of the true distance.
TEST(Bvh, HoveringQueriesOverAModelAreAnsweredExactly) {
  const Mesh m = test::read_asset("bunny.obj");
  const double diagonal = bounding_box(m.V).diagonal();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), height(0, 0.02), size(0.005, 0.06);
  std::uniform_int_distribution<int> face(0, static_cast<int>(m.F.size()) - 1);
  std::vector<std::array<Vec3, 3>> queries;
  std::vector<Vec3> points;
  for (int i = 0; i < 120; ++i) {
    const int f = face(rng);
    const Vec3 n = face_normal(m, f);
    const Tri& t = m.F[f];
    const Vec3 centre = (m.V[t[0]] + m.V[t[1]] + m.V[t[2]]) / 3 + height(rng) * diagonal * n;
    Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    const double s = size(rng) * diagonal, tilt = 0.1 * u(rng);
    auto corner = [&] {
      const double x = u(rng), y = u(rng);
      return Vec3(centre + s * (x * e1 + y * e2 + tilt * (x + y) * n));
    };
    queries.push_back({corner(), corner(), corner()});
    points.push_back(centre);
  }
  const auto [hits, misses] =
      check_triangle_within(m, queries, {0.0025 * diagonal, 0.01 * diagonal});
  EXPECT_GT(hits, 200);
  EXPECT_GT(misses, 200);
  TriangleBvh bvh(m);
  for (const Vec3& p : points) {
    double brute = 1e300;
    for (const Tri& t : m.F)
      brute = std::min(brute, point_triangle_distance_sq(p, m.V[t[0]], m.V[t[1]], m.V[t[2]]));
    EXPECT_EQ(bvh.closest_point(p).distance_sq, brute);
  }
}

TEST(Bvh, LargeMeshesBuiltInThreadsAnswerExactlyAndAlike) {
  // 131k triangles: past the size from which the build runs in threads.
  const Mesh m = test::make_octahedron_sphere(7);
  ASSERT_GT(m.F.size(), 100000u);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const TriangleBvh one(m);
  omp_set_num_threads(2);
  const TriangleBvh two(m);
  omp_set_num_threads(threads);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int i = 0; i < 40; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    int brute_face = -1;
    double brute = 1e300;
    for (size_t f = 0; f < m.F.size(); ++f) {
      const Tri& t = m.F[f];
      const double d2 = point_triangle_distance_sq(p, m.V[t[0]], m.V[t[1]], m.V[t[2]]);
      if (d2 < brute) brute = d2, brute_face = static_cast<int>(f);
    }
    const auto a = one.closest_point(p), b = two.closest_point(p);
    EXPECT_NEAR(a.distance_sq, brute, 1e-12);
    EXPECT_GE(a.face, 0);
    EXPECT_GE(brute_face, 0);
    // The same tree, walked the same way: the same face, bit for bit the same point.
    EXPECT_EQ(a.face, b.face);
    EXPECT_EQ(a.point, b.point);
    // A small triangle about p, at its distance from the sphere, hits and misses alike.
    const double d = std::sqrt(brute);
    const Vec3 q = p + Vec3(0.01, 0, 0), r = p + Vec3(0, 0.01, 0);
    for (double radius : {0.5 * d, d + 0.02}) {
      EXPECT_EQ(one.triangle_within(p, q, r, radius), two.triangle_within(p, q, r, radius));
    }
    EXPECT_TRUE(one.triangle_within(p, q, r, d + 1e-9));
    if (d > 0.03) {
      EXPECT_FALSE(one.triangle_within(p, q, r, 0.9 * (d - 0.015)));
    }
  }
}

// The flip's test of the region it cuts away: whole nodes are judged by their boxes against the
// tetrahedron's planes, which must answer as testing every corner does: for tetrahedra holding
// many nodes whole, thin ones along the surface, ones beside it and ones at a model vertex.
TEST(Bvh, CornerInTetrahedronMatchesBruteForce) {
  for (const Mesh& m : {test::read_asset("bunny.obj"), test::make_octahedron_sphere(7)}) {
    const TriangleBvh bvh(m);
    const Aabb box = bounding_box(m.V);
    const double size = box.diagonal();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(m.V.size()) - 1);
    auto brute = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
      for (const Vec3& p : m.V) {
        if (point_in_tetrahedron(p, a, b, c, d)) return true;
      }
      return false;
    };
    int inside = 0, outside = 0;
    for (int i = 0; i < 300; ++i) {
      // About a model vertex, of a size from 1e-4 to 0.5 of the model, flat in one direction
      // for some.
      const Vec3 at = m.V[pick(rng)];
      const double reach = size * std::pow(10.0, -4 + 3.7 * u(rng));
      auto around = [&]() -> Vec3 {
        return Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 2 * reach;
      };
      Vec3 a = at + around(), b = at + around(), c = at + around(), d = at + around();
      if (i % 3 == 1) d = (a + b + c) / 3 + 1e-3 * around();  // a sliver
      if (i % 5 == 2) a = at;                                 // a corner at the vertex
      if (i % 7 == 3) std::swap(a, b);                        // either orientation
      const bool expected = brute(a, b, c, d);
      ASSERT_EQ(bvh.corner_in_tetrahedron(a, b, c, d), expected) << "tetrahedron " << i;
      (expected ? inside : outside) += 1;
    }
    EXPECT_GT(inside, 50);
    EXPECT_GT(outside, 50);
  }
}

// The build keys centroids relative to the mesh's box in units of a power of two near its size:
// a mesh scaled by a power of two gets the same tree, so at 2^-200 or 2^200 (far beyond a float's
// range, not so far that squared distances leave a double's) the same faces answer, at the scaled
// points. A grid-aligned model ties many
// centroids at the medians the binned splits cut at.
TEST(Bvh, ScaledByAPowerOfTwoTheSameTreeAnswers) {
  Mesh base = test::make_octahedron_sphere(6);  // 32k triangles: binned splits, in threads
  for (Vec3& p : base.V) p = (p * 64).array().round().matrix() / 64;  // ties
  const TriangleBvh unscaled(base);
  for (int exponent : {-200, 200}) {
    Mesh m = base;
    for (Vec3& p : m.V)
      p = Vec3(std::ldexp(p.x(), exponent), std::ldexp(p.y(), exponent),
               std::ldexp(p.z(), exponent));
    const TriangleBvh scaled(m);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.3, 1.3);
    for (int i = 0; i < 100; ++i) {
      const Vec3 p(u(rng), u(rng), u(rng));
      const Vec3 q(std::ldexp(p.x(), exponent), std::ldexp(p.y(), exponent),
                   std::ldexp(p.z(), exponent));
      const auto a = unscaled.closest_point(p), b = scaled.closest_point(q);
      ASSERT_EQ(a.face, b.face) << "point " << i << " at 2^" << exponent;
      EXPECT_EQ(std::ldexp(a.point.x(), exponent), b.point.x());
    }
  }
}

// The search the check's contact test makes: every triangle within r of the query is visited
// (whole nodes are dropped only when none of theirs can be), for triangles hovering over the
// surface, running along it, crossing it and far off; and over the surface, fewer than
// for_each_near visits (on the bunny about half, on a 32k-face sphere about a third).
TEST(Bvh, ForEachNearTriangleVisitsEveryTriangleWithinReach) {
  for (const Mesh& m : {test::read_asset("bunny.obj"), test::make_octahedron_sphere(6)}) {
    const TriangleBvh bvh(m);
    const double size = bounding_box(m.V).diagonal();
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    std::uniform_int_distribution<int> pick(0, static_cast<int>(m.F.size()) - 1);
    long visited_near = 0, visited_box = 0;
    for (int i = 0; i < 300; ++i) {
      const Tri& t = m.F[pick(rng)];
      const Vec3 centre = (m.V[t[0]] + m.V[t[1]] + m.V[t[2]]) / 3;
      const Vec3 normal = (m.V[t[1]] - m.V[t[0]]).cross(m.V[t[2]] - m.V[t[0]]).normalized();
      const double spread = size * (i % 2 ? 0.02 : 0.1);
      const Vec3 lift = normal * size * (i % 3 == 0 ? -0.005 : 0.004 * (i % 5));
      auto near = [&]() -> Vec3 { return centre + lift + spread * Vec3(u(rng), u(rng), u(rng)); };
      const Vec3 a = near(), b = near(), c = near();
      const double r = size * 0.002 * (i % 4);
      // Large, lifted above the surface by more than the reach: where the planes prune.
      const bool hovering = i % 3 != 0 && i % 5 != 0 && i % 2 == 0 && r > 0;
      std::vector<char> seen(m.F.size(), 0);
      bvh.for_each_near_triangle(a, b, c, r, [&](int f) {
        seen[f] = 1;
        visited_near += hovering;
        return true;
      });
      bvh.for_each_near(triangle_box(a, b, c), r, [&](int) {
        visited_box += hovering;
        return true;
      });
      for (size_t f = 0; f < m.F.size(); ++f) {
        const Tri& g = m.F[f];
        if (triangles_within(a, b, c, m.V[g[0]], m.V[g[1]], m.V[g[2]], r) ||
            (r == 0 && triangles_intersect(a, b, c, m.V[g[0]], m.V[g[1]], m.V[g[2]]))) {
          ASSERT_TRUE(seen[f]) << "query " << i << " missed face " << f;
        }
      }
    }
    EXPECT_LT(4 * visited_near, 3 * visited_box);
  }
}

TEST(Bvh, InsideTestsAgree) {
  Mesh m = test::make_octahedron_sphere(3);
  TriangleBvh bvh(m);
  const Vec3 dir = Vec3(0.31, 0.77, 0.56).normalized();
  EXPECT_EQ(bvh.count_ray_hits(Vec3(0.1, 0.2, -0.3), dir) % 2, 1);
  EXPECT_EQ(bvh.count_ray_hits(Vec3(1.2, 0.2, -0.3), dir) % 2, 0);
  EXPECT_NEAR(bvh.winding_number(Vec3(0.1, 0.2, -0.3)), 1.0, 1e-9);
  EXPECT_NEAR(bvh.winding_number(Vec3(1.2, 0.2, -0.3)), 0.0, 1e-9);
}

TEST(Bvh, FirstHitMatchesBruteForce) {
  // Segments from inside, outside and through the cow, some ending on it, some missing it, some
  // along an axis (zero direction components): the first triangle met, and where, are the brute
  // force's, ties to the lower face index.
  const Mesh m = test::read_asset("cow.off");
  const TriangleBvh bvh(m);
  const Aabb box = bounding_box(m.V);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  auto point = [&] {
    const Vec3 r(u(rng), u(rng), u(rng));
    return Vec3(box.min + (box.extent().array() * (1.4 * r.array() - 0.2)).matrix());
  };
  int hits = 0;
  for (int i = 0; i < 600; ++i) {
    const Vec3 p = point();
    Vec3 q = i % 5 == 0 ? m.V[(i * 37) % m.V.size()] : point();
    if (i % 7 == 0) q = Vec3(q.x(), p.y(), p.z());  // along x
    TriangleBvh::Hit brute;
    brute.t = std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < m.F.size(); ++f) {
      const Vec3 &a = m.V[m.F[f][0]], &b = m.V[m.F[f][1]], &c = m.V[m.F[f][2]];
      if (!segment_intersects_triangle(p, q, a, b, c)) continue;
      const Vec3 n = (b - a).cross(c - a);
      const double along = n.dot(q - p);
      const double t = along != 0 ? std::clamp(n.dot(a - p) / along, 0.0, 1.0) : 0.0;
      if (t < brute.t) brute = {static_cast<int>(f), t};
    }
    if (brute.face < 0) brute.t = 0;
    const TriangleBvh::Hit hit = bvh.first_hit(p, q);
    EXPECT_EQ(hit.face, brute.face) << i;
    EXPECT_EQ(hit.t, brute.t) << i;
    hits += hit.face >= 0;
  }
  EXPECT_GT(hits, 100);
  EXPECT_LT(hits, 500);
}

}  // namespace
}  // namespace autocage
