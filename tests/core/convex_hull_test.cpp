#include "core/convex_hull.h"

#include <gtest/gtest.h>

#include <random>

#include "core/bv_tree.h"
#include "core/errors.h"
#include "expect_mesh.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// Closed, convex, outward, and holding every input point.
void expect_convex_hull_of(const Mesh& hull, const std::vector<Vec3>& pts) {
  ASSERT_FALSE(hull.empty());
  const double eps = 1e-9 * bounding_box(pts).diagonal();
  test::expect_edges_paired(hull);
  EXPECT_GT(signed_volume(hull), 0);
  for (int f = 0; f < static_cast<int>(hull.F.size()); ++f) {
    const Vec3 n = face_normal(hull, f);
    const Vec3& a = hull.V[hull.F[f][0]];
    for (const Vec3& p : hull.V) EXPECT_LE(n.dot(p - a), eps);
    for (const Vec3& p : pts) EXPECT_LE(n.dot(p - a), eps);
  }
  // Every hull vertex is one of the points.
  for (const Vec3& v : hull.V) {
    bool found = false;
    for (const Vec3& p : pts) found = found || (p - v).norm() <= eps;
    EXPECT_TRUE(found);
  }
  // Euler: a closed genus-0 triangulation.
  EXPECT_EQ(hull.F.size(), 2 * hull.V.size() - 4);
}

TEST(ConvexHull, CubeCornersGiveTwelveTrianglesAndUnitVolume) {
  Mesh cube = test::make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  Mesh hull = convex_hull(cube.V);
  expect_convex_hull_of(hull, cube.V);
  EXPECT_EQ(hull.V.size(), 8u);
  EXPECT_EQ(hull.F.size(), 12u);
  EXPECT_NEAR(signed_volume(hull), 1.0, 1e-12);
  EXPECT_NEAR(surface_area(hull), 6.0, 1e-12);
}

TEST(ConvexHull, DropsInteriorCoplanarAndDuplicatePoints) {
  Mesh cube = test::make_box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  std::vector<Vec3> pts = cube.V;
  pts.insert(pts.end(), cube.V.begin(), cube.V.end());  // duplicates
  pts.emplace_back(0, 0, 0);                            // interior
  pts.emplace_back(0, 0, 1);                            // face centre
  pts.emplace_back(1, 0, 1);                            // edge midpoint
  Mesh hull = convex_hull(pts);
  expect_convex_hull_of(hull, pts);
  EXPECT_EQ(hull.V.size(), 8u);
  EXPECT_NEAR(signed_volume(hull), 8.0, 1e-12);
}

TEST(ConvexHull, SphereAndNonConvexShapes) {
  Mesh sphere = test::make_uv_sphere(Vec3(1, 2, 3), 2.0, 12);
  Mesh hs = convex_hull(sphere.V);
  expect_convex_hull_of(hs, sphere.V);
  EXPECT_EQ(hs.V.size(), sphere.V.size());
  EXPECT_NEAR(signed_volume(hs), signed_volume(sphere), 1e-9);
  Mesh l = test::make_l_shape();
  Mesh hl = convex_hull(l.V);
  expect_convex_hull_of(hl, l.V);
  EXPECT_EQ(hl.V.size(), 10u);  // the re-entrant corner's two vertices are inside
  EXPECT_NEAR(signed_volume(hl), 3.5, 1e-12);
  Mesh torus = test::make_torus(2, 0.5, 24, 12);
  expect_convex_hull_of(convex_hull(torus.V), torus.V);
}

TEST(ConvexHull, RandomCloudsFarFromOrigin) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Vec3> pts;
    for (int i = 0; i < 200; ++i)
      pts.push_back(Vec3(g(rng), g(rng), g(rng)) + Vec3(500, -300, 100));
    expect_convex_hull_of(convex_hull(pts), pts);
  }
}

TEST(ConvexHull, HullOfLeafBoxCorners) {
  Mesh torus = test::make_torus(2, 0.7, 48, 24);
  for (BvType type : {BvType::Aabb, BvType::Obb}) {
    BvTree tree = build_bv_tree(torus.V, {type}, {SplitPlan::parse("y,y,x,x")});
    std::vector<Vec3> corners;
    for (int l : tree.leaves) {
      for (const Vec3& c : tree.nodes[l].box.corners()) corners.push_back(c);
    }
    Mesh hull = convex_hull(corners);
    expect_convex_hull_of(hull, corners);
    // The leaf boxes hold the model, so their hull does too.
    const double eps = 1e-9 * bounding_box(torus.V).diagonal();
    for (int f = 0; f < static_cast<int>(hull.F.size()); ++f) {
      const Vec3 n = face_normal(hull, f);
      for (const Vec3& p : torus.V) EXPECT_LE(n.dot(p - hull.V[hull.F[f][0]]), eps);
    }
  }
}

TEST(ConvexHull, AssetsAndTheirLeafBoxes) {
  for (const std::string& name : test::asset_names()) {
    SCOPED_TRACE(name);
    const Mesh m = test::read_asset(name);
    Mesh hull = convex_hull(m.V);
    expect_convex_hull_of(hull, m.V);
    EXPECT_LT(hull.V.size(), m.V.size());
    BvTree tree = build_bv_tree(m.V, {BvType::Obb}, {SplitPlan::parse("octree:2")});
    std::vector<Vec3> corners;
    for (int l : tree.leaves) {
      for (const Vec3& c : tree.nodes[l].box.corners()) corners.push_back(c);
    }
    Mesh leaf = convex_hull(corners);
    expect_convex_hull_of(leaf, corners);
    EXPECT_GE(signed_volume(leaf), signed_volume(hull) * (1 - 1e-9));
  }
}

TEST(ConvexHull, FlatInputRaisesInputError) {
  const std::vector<std::vector<Vec3>> flat = {
      {},
      {Vec3(1, 1, 1)},
      {Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)},
      {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2), Vec3(5, 5, 5)},
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(0.5, 0.2, 0)},
  };
  for (const auto& pts : flat) {
    try {
      convex_hull(pts);
      ADD_FAILURE() << pts.size() << " flat points accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("points are flat: ", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(convex_hull({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, NAN)}),
               InputError);
}

}  // namespace
}  // namespace autocage
