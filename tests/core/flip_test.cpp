#include "core/flip.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/check.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// The octahedron with vertices at +-2 on the axes, outward. Every edge flip cuts a tetrahedron
// off it through the centre.
Mesh octahedron() {
  Mesh m;
  m.V = {Vec3(2, 0, 0),  Vec3(-2, 0, 0), Vec3(0, 2, 0),
         Vec3(0, -2, 0), Vec3(0, 0, 2),  Vec3(0, 0, -2)};
  m.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

Mesh join(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const int base = static_cast<int>(m.V.size());
  m.V.insert(m.V.end(), b.V.begin(), b.V.end());
  for (Tri t : b.F) m.F.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

TEST(Flip, OctahedronIsValid) {
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 0.3, 8);
  const CageCheck c = check_cage(model, octahedron());
  EXPECT_TRUE(c.valid()) << c.reason;
}

TEST(Flip, FlipsThatClearTheModelLowerTheVolumeAndKeepTheCageValid) {
  // A small model off in the -x-y quadrant leaves room to cut the +x+y edge's tetrahedron away.
  const Mesh model = test::make_uv_sphere(Vec3(-0.6, -0.6, 0), 0.25, 8);
  const TriangleBvh bvh(model);
  Mesh cage = octahedron();
  const double before = signed_volume(cage);
  FlipStats stats;
  tighten_by_flips(cage, bvh, 0.01, {}, &stats);
  EXPECT_GE(stats.flips, 1);
  EXPECT_LT(signed_volume(cage), before - 1e-6);
  EXPECT_NEAR(before - signed_volume(cage), stats.removed_volume, 1e-9);
  EXPECT_EQ(cage.F.size(), 8u);
  const CageCheck c = check_cage(model, cage);
  EXPECT_TRUE(c.valid()) << c.reason;
}

TEST(Flip, AModelInTheWayBlocksEveryFlip) {
  // A sphere at the centre: every flip's new triangles pass through it.
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 0.3, 8);
  const TriangleBvh bvh(model);
  Mesh cage = octahedron();
  FlipStats stats;
  tighten_by_flips(cage, bvh, 0.01, {}, &stats);
  EXPECT_EQ(stats.flips, 0);
  EXPECT_EQ(cage.F, octahedron().F);
}

TEST(Flip, APieceInsideTheCutTetrahedronStaysInside) {
  // The speck near the +x+y edge is clear of both new triangles of that edge's flip (the planes
  // x = 0 and y = 0) but inside the tetrahedron it would cut away: the flip must be refused.
  const Mesh model = join(test::make_uv_sphere(Vec3(-0.6, -0.6, 0), 0.25, 8),
                          test::make_uv_sphere(Vec3(0.7, 0.7, 0), 0.05, 6));
  const TriangleBvh bvh(model);
  Mesh cage = octahedron();
  tighten_by_flips(cage, bvh, 0.01);
  const CageCheck c = check_cage(model, cage);
  EXPECT_TRUE(c.valid()) << c.reason;
}

// Does an edge of `m` join vertices a and b?
bool has_edge(const Mesh& m, int a, int b) {
  for (const Tri& t : m.F) {
    for (int k = 0; k < 3; ++k) {
      if (std::minmax(t[k], t[(k + 1) % 3]) == std::minmax(a, b)) return true;
    }
  }
  return false;
}

TEST(Flip, AnotherPieceOfTheCageInTheWayBlocksAFlipThatWouldCrossIt) {
  // Alone, the octahedron flips its +x+y edge to the z axis (the model leaves room for that one),
  // with a new triangle in the plane y = 0. A small closed piece of the cage inside the
  // octahedron, across that plane at (1, 0, 0.3), must keep that flip from being made.
  const Mesh model = test::make_uv_sphere(Vec3(-0.6, -0.6, 0), 0.25, 8);
  const TriangleBvh bvh(model);
  Mesh alone = octahedron();
  tighten_by_flips(alone, bvh, 0.01);
  ASSERT_TRUE(has_edge(alone, 4, 5));
  Mesh piece = octahedron();
  for (Vec3& v : piece.V) v = Vec3(1, 0, 0.3) + 0.1 * v;
  Mesh cage = join(octahedron(), piece);
  tighten_by_flips(cage, bvh, 0.01);
  EXPECT_FALSE(has_edge(cage, 4, 5));
  const CageCheck c = check_cage(model, cage);
  EXPECT_EQ(c.status[static_cast<int>(CheckKind::NoSelfIntersection)], CheckStatus::Passed)
      << c.reason;
}

TEST(Flip, ACoarseCageAroundTheBunnyGetsSmallerAndStaysValid) {
  const Mesh model = test::read_asset("bunny.obj");
  const TriangleBvh bvh(model);
  // A valid, deliberately loose cage: a subdivided, inflated box, with its flat faces bent
  // outward a little so that flips have volume to remove.
  const Aabb box = bounding_box(model.V);
  const Vec3 c = box.center(), h = 0.6 * box.extent();
  Mesh cage = subdivide_midpoint(test::make_box(c - h, c + h));
  for (Vec3& v : cage.V) v = c + (v - c) * (1.0 + 0.1 * ((v - c).cwiseQuotient(h)).norm());
  ASSERT_TRUE(check_cage(model, cage).valid());
  const double before = signed_volume(cage);
  FlipStats stats;
  tighten_by_flips(cage, bvh, 0.005 * box.diagonal(), {}, &stats);
  EXPECT_GT(stats.flips, 0);
  EXPECT_LT(signed_volume(cage), before);
  const CageCheck after = check_cage(model, cage);
  EXPECT_TRUE(after.valid()) << after.reason;
}

}  // namespace
}  // namespace autocage
