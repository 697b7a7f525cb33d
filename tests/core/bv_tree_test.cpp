#include "core/bv_tree.h"

#include <gtest/gtest.h>

#include <random>

#include "core/errors.h"
#include "test_meshes.h"

namespace autocage {
namespace {

std::vector<Vec3> random_cloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(2 * u(rng), u(rng), 0.5 * u(rng));
  return pts;
}

// Every vertex in exactly one leaf, leaves' boxes hold their vertices, structure consistent.
void expect_valid_tree(const BvTree& tree, const std::vector<Vec3>& pts, int max_depth) {
  ASSERT_FALSE(tree.nodes.empty());
  const double eps = 1e-9 * bounding_box(pts).diagonal();
  std::vector<int> count(pts.size(), 0);
  for (int leaf : tree.leaves) {
    const BvNode& n = tree.nodes[leaf];
    EXPECT_TRUE(n.children.empty());
    EXPECT_LE(n.depth, max_depth);
    EXPECT_FALSE(n.vertices.empty());
    for (int v : n.vertices) {
      ++count[v];
      EXPECT_TRUE(n.box.contains(pts[v], eps));
    }
  }
  for (size_t v = 0; v < pts.size(); ++v) EXPECT_EQ(count[v], 1) << v;
  for (size_t i = 0; i < tree.nodes.size(); ++i) {
    const BvNode& n = tree.nodes[i];
    EXPECT_TRUE(n.box.half.allFinite());
    EXPECT_NEAR(n.box.axes.determinant(), 1.0, 1e-9);
    size_t sum = 0;
    for (int c : n.children) {
      EXPECT_EQ(tree.nodes[c].parent, static_cast<int>(i));
      EXPECT_EQ(tree.nodes[c].depth, n.depth + 1);
      sum += tree.nodes[c].vertices.size();
    }
    if (!n.children.empty()) {
      EXPECT_EQ(sum, n.vertices.size());
    }
    if (n.children.empty() && n.depth < max_depth) {
      EXPECT_LT(n.vertices.size(), 2u);
    }
  }
  EXPECT_EQ(tree.nodes[0].vertices.size(), pts.size());
}

TEST(SplitPlan, ParsesAndPrints) {
  SplitPlan p = SplitPlan::parse("y,y,x,x");
  EXPECT_EQ(p.kind, SplitPlan::Kind::Axes);
  EXPECT_EQ(p.axes, (std::vector<int>{1, 1, 0, 0}));
  EXPECT_EQ(p.levels(), 4);
  EXPECT_EQ(p.str(), "y,y,x,x");
  EXPECT_EQ(SplitPlan::parse(" z , x ").str(), "z,x");
  SplitPlan o = SplitPlan::parse("octree:2");
  EXPECT_EQ(o.kind, SplitPlan::Kind::Octree);
  EXPECT_EQ(o.levels(), 2);
  EXPECT_EQ(o.str(), "octree:2");
  EXPECT_EQ(SplitPlan::parse("longest:8").str(), "longest:8");
  EXPECT_EQ(SplitPlan::parse("x,y,z,x,y,z,x,y,z,x,y,z").levels(), 12);
  EXPECT_EQ(SplitPlan().str(), "y,y,x,x");
}

TEST(SplitPlan, RejectsWhatIsNotAllowed) {
  for (const char* bad : {"", "w", "x,,y", "x,", "xy", "octree:0", "octree:9", "octree:",
                          "octree:a", "longest:-1", "x,y,z,x,y,z,x,y,z,x,y,z,x", "octree", "X"}) {
    try {
      SplitPlan::parse(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const OptionError& e) {
      EXPECT_NE(std::string(e.what()).find("octree:D"), std::string::npos) << e.what();
    }
  }
}

TEST(BvTree, PaperPlanGivesAtMostSixteenLeavesAtDepthFour) {
  auto pts = random_cloud(5000, 1);
  for (BvType type : {BvType::Aabb, BvType::Obb}) {
    BvTree t = build_bv_tree(pts, {type}, {SplitPlan::parse("y,y,x,x")});
    expect_valid_tree(t, pts, 4);
    EXPECT_EQ(t.leaves.size(), 16u);
    for (int l : t.leaves) EXPECT_EQ(t.nodes[l].depth, 4);
    Box root = fit_box(pts, {}, type);
    EXPECT_TRUE(t.nodes[0].box.half.isApprox(root.half));
  }
}

TEST(BvTree, AabbAxisSplitsSeparateAtTheCentroid) {
  auto pts = random_cloud(2000, 2);
  BvTree t = build_bv_tree(pts, {BvType::Aabb}, {SplitPlan::parse("y")});
  ASSERT_EQ(t.leaves.size(), 2u);
  double cy = 0;
  for (const Vec3& p : pts) cy += p.y() / pts.size();
  const BvNode &lo = t.nodes[t.leaves[0]], &hi = t.nodes[t.leaves[1]];
  for (int v : lo.vertices) EXPECT_LE(pts[v].y(), cy);
  for (int v : hi.vertices) EXPECT_GT(pts[v].y(), cy);
}

TEST(BvTree, ObbSplitsAcrossTheNodesLongestPrincipalAxis) {
  // A long rotated bar: "x" for an OBB cuts across its length, whatever the world axes.
  Mat3 r = Eigen::AngleAxisd(0.6, Vec3(0, 0, 1)).toRotationMatrix();
  std::vector<Vec3> pts;
  for (const Vec3& p : random_cloud(2000, 3)) pts.push_back(r * Vec3(5 * p.x(), p.y(), p.z()));
  BvTree t = build_bv_tree(pts, {BvType::Obb}, {SplitPlan::parse("x")});
  ASSERT_EQ(t.leaves.size(), 2u);
  for (int l : t.leaves) EXPECT_LT(t.nodes[l].box.half[0], 0.6 * t.nodes[0].box.half[0]);
  BvTree lt = build_bv_tree(pts, {BvType::Aabb}, {SplitPlan::parse("longest:1")});
  expect_valid_tree(lt, pts, 1);
}

TEST(BvTree, OctreeAndLongestBounds) {
  auto pts = random_cloud(3000, 4);
  for (BvType type : {BvType::Aabb, BvType::Obb}) {
    BvTree o = build_bv_tree(pts, {type}, {SplitPlan::parse("octree:2")});
    expect_valid_tree(o, pts, 2);
    EXPECT_LE(o.leaves.size(), 64u);
    EXPECT_GT(o.leaves.size(), 32u);
    BvTree l = build_bv_tree(pts, {type}, {SplitPlan::parse("longest:5")});
    expect_valid_tree(l, pts, 5);
    EXPECT_EQ(l.leaves.size(), 32u);
  }
}

TEST(BvTree, SmallAndDegenerateInputsStayLeaves) {
  std::vector<Vec3> one = {Vec3(1, 1, 1)};
  BvTree t = build_bv_tree(one, {BvType::Obb}, {SplitPlan::parse("octree:3")});
  EXPECT_EQ(t.nodes.size(), 1u);
  ASSERT_EQ(t.leaves.size(), 1u);
  EXPECT_EQ(t.leaves[0], 0);
  std::vector<Vec3> same(10, Vec3(2, 0, 0));
  BvTree s = build_bv_tree(same, {BvType::Obb}, {SplitPlan::parse("y,y,x,x")});
  expect_valid_tree(s, same, 4);
  EXPECT_EQ(s.leaves.size(), 1u);  // everything on the plane goes to one side
  std::vector<Vec3> flat;
  for (int i = 0; i < 100; ++i) flat.emplace_back(i % 10, i / 10, 0);
  for (BvType type : {BvType::Aabb, BvType::Obb}) {
    BvTree f = build_bv_tree(flat, {type}, {SplitPlan::parse("octree:3")});
    expect_valid_tree(f, flat, 3);
  }
}

TEST(BvTree, DeepOctreeOnMeshKeepsPartition) {
  Mesh torus = test::make_torus(2, 0.5, 64, 32);
  BvTree t = build_bv_tree(torus.V, {BvType::Aabb}, {SplitPlan::parse("octree:8")});
  expect_valid_tree(t, torus.V, 8);
}

TEST(BvTree, AssetsPartitionForEveryPlan) {
  for (const std::string& name : test::asset_names()) {
    SCOPED_TRACE(name);
    const Mesh m = test::read_asset(name);
    for (BvType type : {BvType::Aabb, BvType::Obb}) {
      BvTree t = build_bv_tree(m.V, {type}, {SplitPlan::parse("y,y,x,x")});
      expect_valid_tree(t, m.V, 4);
      EXPECT_LE(t.leaves.size(), 16u);
      BvTree o = build_bv_tree(m.V, {type}, {SplitPlan::parse("octree:2")});
      expect_valid_tree(o, m.V, 2);
      EXPECT_LE(o.leaves.size(), 64u);
    }
  }
}

}  // namespace
}  // namespace autocage
