#include "core/edge_table.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "test_meshes.h"

namespace autocage {
namespace {

Mesh unit_box() { return test::make_box(Vec3::Zero(), Vec3::Ones()); }

// The table as a plain map, built the slow way: undirected edge -> its uses (2 side + forward).
std::map<std::array<int, 2>, std::vector<int>> edge_map(const Mesh& mesh) {
  std::map<std::array<int, 2>, std::vector<int>> uses;
  for (int f = 0; f < static_cast<int>(mesh.F.size()); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int p = mesh.F[f][k], q = mesh.F[f][(k + 1) % 3];
      if (p != q) uses[{std::min(p, q), std::max(p, q)}].push_back(2 * (3 * f + k) + (p < q));
    }
  }
  return uses;
}

void expect_table_is_the_map(const Mesh& mesh) {
  const EdgeTable table = edge_table(mesh);
  const auto uses = edge_map(mesh);
  ASSERT_EQ(table.size(), static_cast<int>(uses.size()));
  ASSERT_EQ(table.first.size(), uses.size() + 1);
  int e = 0;
  for (const auto& [edge, list] : uses) {
    ASSERT_EQ(table.edges[e], edge) << "edge " << e;
    ASSERT_EQ(std::vector<int>(table.use.begin() + table.first[e],
                               table.use.begin() + table.first[e + 1]),
              list)
        << "edge " << e;
    ++e;
  }
  // The counts, which are made without the table, from the map.
  EdgeCounts expected;
  for (const auto& [edge, list] : uses) {
    const int n = static_cast<int>(list.size());
    int forward = 0;
    for (int u : list) forward += u & 1;
    expected.boundary += n == 1;
    expected.nonmanifold += n > 2;
    expected.misoriented += n >= 2 && 2 * forward != n;
    expected.paired = expected.paired && n % 2 == 0;
  }
  const EdgeCounts counts = count_edges(mesh);
  EXPECT_EQ(counts.boundary, expected.boundary);
  EXPECT_EQ(counts.nonmanifold, expected.nonmanifold);
  EXPECT_EQ(counts.misoriented, expected.misoriented);
  EXPECT_EQ(counts.paired, expected.paired);
}

TEST(EdgeTable, ClosedBoxHasEachEdgeInTwoOppositeSides) {
  const Mesh box = unit_box();
  const EdgeTable table = edge_table(box);
  EXPECT_EQ(table.size(), 18);  // V - E + F = 8 - 18 + 12 = 2
  for (int e = 0; e < table.size(); ++e) {
    ASSERT_EQ(table.uses(e), 2);
    const int u = table.use[table.first[e]], w = table.use[table.first[e] + 1];
    EXPECT_NE(EdgeTable::forward(u), EdgeTable::forward(w));
    EXPECT_LT(EdgeTable::face(u), EdgeTable::face(w));
    EXPECT_LT(table.edges[e][0], table.edges[e][1]);
  }
  const EdgeCounts counts = count_edges(box);
  EXPECT_EQ(counts.boundary, 0);
  EXPECT_EQ(counts.nonmanifold, 0);
  EXPECT_EQ(counts.misoriented, 0);
  EXPECT_TRUE(counts.closed());
  expect_table_is_the_map(box);
}

TEST(EdgeTable, SidesFindTheirEdges) {
  const Mesh box = unit_box();
  const EdgeTable table = edge_table(box);
  const std::vector<int> side_edge = side_edges(table, static_cast<int>(box.F.size()));
  for (int f = 0; f < static_cast<int>(box.F.size()); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int p = box.F[f][k], q = box.F[f][(k + 1) % 3];
      const int e = side_edge[3 * f + k];
      ASSERT_GE(e, 0);
      EXPECT_EQ(table.edges[e], (std::array<int, 2>{std::min(p, q), std::max(p, q)}));
      EXPECT_EQ(table.find(p, q), e);
      EXPECT_EQ(table.find(q, p), e);
    }
  }
  EXPECT_EQ(table.find(0, 7), -1);  // a diagonal through the box, no edge
}

TEST(EdgeTable, MissingFaceLeavesThreeBoundaryEdges) {
  Mesh open = unit_box();
  open.F.pop_back();
  const EdgeCounts counts = count_edges(open);
  EXPECT_EQ(counts.boundary, 3);
  EXPECT_FALSE(counts.paired);
  EXPECT_FALSE(counts.closed());
  EXPECT_EQ(counts.misoriented, 0);
  expect_table_is_the_map(open);
}

TEST(EdgeTable, FlippedFaceDisagreesAlongItsThreeEdges) {
  Mesh flipped = unit_box();
  std::swap(flipped.F[4][1], flipped.F[4][2]);
  const EdgeCounts counts = count_edges(flipped);
  EXPECT_EQ(counts.misoriented, 3);
  EXPECT_TRUE(counts.closed());
  expect_table_is_the_map(flipped);
}

TEST(EdgeTable, BoxesSharingAnEdgeMakeOneNonManifoldEdge) {
  // The second box's edge from (1, 1, 0) to (1, 1, 1) is the first's edge from vertex 3 to 7.
  const Mesh a = unit_box(), b = test::make_box(Vec3(1, 1, 0), Vec3(2, 2, 1));
  Mesh both = a;
  std::vector<int> map(b.V.size());
  for (size_t i = 0; i < b.V.size(); ++i) {
    const auto it = std::find(a.V.begin(), a.V.end(), b.V[i]);
    if (it != a.V.end()) {
      map[i] = static_cast<int>(it - a.V.begin());
    } else {
      map[i] = static_cast<int>(both.V.size());
      both.V.push_back(b.V[i]);
    }
  }
  for (const Tri& t : b.F) both.F.push_back({map[t[0]], map[t[1]], map[t[2]]});
  const EdgeTable table = edge_table(both);
  EXPECT_EQ(table.size(), 35);
  EXPECT_EQ(table.uses(table.find(3, 7)), 4);
  const EdgeCounts counts = count_edges(both);
  EXPECT_EQ(counts.nonmanifold, 1);
  EXPECT_EQ(counts.boundary, 0);
  EXPECT_EQ(counts.misoriented, 0);
  EXPECT_TRUE(counts.closed());  // closed in the sense of inside and outside, not manifold
  expect_table_is_the_map(both);
}

TEST(EdgeTable, SideFromAVertexToItselfIsNoEdge) {
  Mesh m = unit_box();
  m.F.push_back({0, 0, 1});  // sides 0 -> 0 (no edge), 0 -> 1, 1 -> 0
  const EdgeTable table = edge_table(m);
  EXPECT_EQ(table.size(), 18);
  EXPECT_EQ(table.uses(table.find(0, 1)), 4);
  const std::vector<int> side_edge = side_edges(table, static_cast<int>(m.F.size()));
  EXPECT_EQ(side_edge[3 * 12 + 0], -1);
  EXPECT_EQ(side_edge[3 * 12 + 1], table.find(0, 1));
  expect_table_is_the_map(m);
}

TEST(EdgeTable, LargeMeshIsTheSameTableAsBuiltTheSlowWay) {
  // 163842 vertices: the buckets are sorted in threads.
  const Mesh sphere = make_icosphere(7);
  ASSERT_GT(sphere.V.size(), 1u << 16);
  expect_table_is_the_map(sphere);
  const EdgeTable table = edge_table(sphere);
  EXPECT_EQ(3 * sphere.F.size(), 2 * table.edges.size());
  EXPECT_TRUE(count_edges(sphere).closed());
  EXPECT_EQ(unique_edges(sphere), table.edges);
}

TEST(EdgeTable, EmptyMeshHasNoEdges) {
  const EdgeTable table = edge_table(Mesh{});
  EXPECT_EQ(table.size(), 0);
  EXPECT_EQ(table.first, std::vector<int>{0});
  EXPECT_TRUE(count_edges(Mesh{}).closed());
}

}  // namespace
}  // namespace autocage
