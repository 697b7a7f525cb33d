#include "core/union_find.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "test_meshes.h"

namespace autocage {
namespace {

// The vertices of `mesh` joined through its faces, in the order `faces` lists them.
UnionFind vertex_pieces(const Mesh& mesh, const std::vector<int>& faces) {
  UnionFind pieces(static_cast<int>(mesh.V.size()));
  for (int f : faces) {
    pieces.unite(mesh.F[f][0], mesh.F[f][1]);
    pieces.unite(mesh.F[f][1], mesh.F[f][2]);
  }
  return pieces;
}

TEST(UnionFind, SeparateBallsArePiecesRootedAtTheirSmallestVertex) {
  const Mesh balls = test::make_ball_lattice(2, 3.0);  // 8 balls, each its own block of vertices
  const int per_ball = static_cast<int>(balls.V.size()) / 8;
  std::vector<int> faces(balls.F.size());
  std::iota(faces.begin(), faces.end(), 0);
  UnionFind pieces = vertex_pieces(balls, faces);
  int roots = 0;
  for (int v = 0; v < pieces.size(); ++v) {
    roots += pieces.is_root(v);
    EXPECT_EQ(pieces.find(v), v / per_ball * per_ball) << "vertex " << v;
  }
  EXPECT_EQ(roots, 8);
}

TEST(UnionFind, RootsDoNotDependOnTheOrderOfTheUnions) {
  const Mesh balls = test::make_ball_lattice(2, 3.0);
  std::vector<int> faces(balls.F.size());
  std::iota(faces.begin(), faces.end(), 0);
  UnionFind in_order = vertex_pieces(balls, faces);
  std::mt19937 rng(3);
  std::shuffle(faces.begin(), faces.end(), rng);
  UnionFind shuffled = vertex_pieces(balls, faces);
  std::reverse(faces.begin(), faces.end());
  UnionFind reversed = vertex_pieces(balls, faces);
  for (int v = 0; v < in_order.size(); ++v) {
    EXPECT_EQ(shuffled.find(v), in_order.find(v));
    EXPECT_EQ(reversed.find(v), in_order.find(v));
  }
}

TEST(UnionFind, UniteSaysWhetherTheSetsWereApart) {
  UnionFind sets(5);
  EXPECT_TRUE(sets.unite(3, 4));
  EXPECT_FALSE(sets.unite(4, 3));
  EXPECT_TRUE(sets.unite(4, 1));
  EXPECT_FALSE(sets.unite(3, 1));
  EXPECT_EQ(sets.find(4), 1);
  EXPECT_EQ(sets.find(0), 0);
  EXPECT_EQ(sets.find(2), 2);
  sets.reset(3);
  EXPECT_EQ(sets.size(), 3);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(sets.is_root(i));
}

}  // namespace
}  // namespace autocage
