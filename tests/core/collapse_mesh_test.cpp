#include "core/collapse_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <set>

#include "core/edge_table.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// Collapses edge (u, v) of `m` (its tree built) to the midpoint if the edge is on two faces and the
// link condition holds; says whether it did.
bool collapse_to_middle(CollapseMesh& m, int u, int v) {
  std::vector<int> around;
  int shared[2];
  if (!m.gather(u, v, around, shared) || !m.link_holds(u, v)) return false;
  std::vector<FanFace> fan;
  m.build_fan(u, v, around, shared, fan);
  m.V[u] = 0.5 * (m.V[u] + m.V[v]);
  m.apply(u, v, shared, fan);
  return true;
}

int euler_characteristic(const Mesh& mesh) {
  return static_cast<int>(mesh.V.size()) - edge_table(mesh).size() +
         static_cast<int>(mesh.F.size());
}

// Every edge of `mesh` on two faces that run it opposite ways, and V - E + F = `euler`.
void expect_closed(const Mesh& mesh, int euler) {
  const EdgeTable table = edge_table(mesh);
  for (int e = 0; e < table.size(); ++e) {
    ASSERT_EQ(table.uses(e), 2) << "edge " << e;
    const int s0 = table.use[table.first[e]], s1 = table.use[table.first[e] + 1];
    EXPECT_NE(s0 % 2, s1 % 2) << "edge " << e << " runs the same way on both faces";
  }
  EXPECT_EQ(euler_characteristic(mesh), euler);
}

// The lists of faces around each vertex are those of the live faces, the vertices alive are
// those with faces, and the counts agree.
void expect_consistent(const CollapseMesh& m) {
  int live = 0;
  std::vector<std::set<int>> expected(m.V.size());
  for (size_t f = 0; f < m.F.size(); ++f) {
    if (!m.alive[f]) continue;
    ++live;
    for (int x : m.F[f]) {
      EXPECT_TRUE(m.vertex_alive[x]) << "face " << f << " uses dead vertex " << x;
      expected[x].insert(static_cast<int>(f));
    }
  }
  EXPECT_EQ(m.face_count, live);
  for (size_t x = 0; x < m.V.size(); ++x) {
    EXPECT_EQ(static_cast<bool>(m.vertex_alive[x]), !expected[x].empty()) << "vertex " << x;
    EXPECT_EQ(m.vf[x].size(), expected[x].size()) << "vertex " << x;
    EXPECT_EQ(std::set<int>(m.vf[x].begin(), m.vf[x].end()), expected[x]) << "vertex " << x;
  }
}

TEST(CollapseMesh, GatherFindsTheStarAndTheEdgesTwoFaces) {
  const Mesh sphere = test::make_octahedron_sphere(2);
  const CollapseMesh m(sphere);
  std::vector<int> around;
  int shared[2];
  for (const auto& [u, v] : edge_table(sphere).edges) {
    ASSERT_TRUE(m.gather(u, v, around, shared));
    EXPECT_NE(shared[0], shared[1]);
    for (int s : shared)
      EXPECT_TRUE(CollapseMesh::has(sphere.F[s], u) && CollapseMesh::has(sphere.F[s], v));
    std::set<int> star(m.vf[u].begin(), m.vf[u].end());
    star.insert(m.vf[v].begin(), m.vf[v].end());
    EXPECT_EQ(std::set<int>(around.begin(), around.end()), star);
    EXPECT_EQ(around.size(), star.size()) << "a face gathered twice";
  }
}

TEST(CollapseMesh, LinkConditionIsTwoCommonNeighbours) {
  // Collapse edges of a sphere until none may collapse, checking every edge's link condition
  // against the neighbours of its ends at every stage.
  CollapseMesh m(test::make_octahedron_sphere(1));
  for (bool collapsed = true; collapsed;) {
    collapsed = false;
    const Mesh now = m.compact();
    const std::vector<std::vector<int>> nb = vertex_neighbours(now);
    CollapseMesh fresh(now);
    fresh.rebuild_tree();
    for (const auto& [u, v] : edge_table(now).edges) {
      std::vector<int> common;
      std::set_intersection(nb[u].begin(), nb[u].end(), nb[v].begin(), nb[v].end(),
                            std::back_inserter(common));
      const bool expected = common.size() == 2 && now.F.size() > 4;
      EXPECT_EQ(fresh.link_holds(u, v), expected) << "edge " << u << " " << v;
    }
    for (const auto& [u, v] : edge_table(now).edges) {
      if (collapse_to_middle(fresh, u, v)) {
        m = fresh;
        collapsed = true;
        break;
      }
    }
  }
  // What no collapse can reduce further without breaking manifoldness: a tetrahedron.
  EXPECT_EQ(m.face_count, 4);
}

TEST(CollapseMesh, CollapsesKeepTheMeshClosedAndTheListsTrue) {
  for (const Mesh& start : {test::make_octahedron_sphere(3), test::make_torus(2, 0.7, 16, 10)}) {
    const int euler = euler_characteristic(start);
    CollapseMesh m(start);
    m.rebuild_tree();
    int made = 0;
    for (int round = 0; round < 40; ++round) {
      const Mesh now = m.compact();
      // Collapse the first edge of the live faces that may collapse, by the input's numbering.
      bool collapsed = false;
      for (size_t f = 0; f < m.F.size() && !collapsed; ++f) {
        if (!m.alive[f]) continue;
        collapsed = collapse_to_middle(m, m.F[f][0], m.F[f][1]);
      }
      ASSERT_TRUE(collapsed);
      ++made;
      expect_consistent(m);
      const Mesh after = m.compact();
      EXPECT_EQ(static_cast<int>(after.F.size()), m.face_count);
      EXPECT_EQ(after.F.size() + 2, now.F.size());
      expect_closed(after, euler);
    }
    EXPECT_EQ(m.face_count, static_cast<int>(start.F.size()) - 2 * made);
  }
}

TEST(CollapseMeshRing, IsTheNeighboursOfTheNewVertex) {
  CollapseMesh m(test::make_octahedron_sphere(2));
  m.rebuild_tree();
  const int u = m.F[0][0], v = m.F[0][1];
  ASSERT_TRUE(collapse_to_middle(m, u, v));
  std::vector<int> ring;
  m.ring(u, ring);
  const Mesh now = m.compact();
  // The compacted mesh renumbers vertices; compare neighbours through positions.
  std::set<std::array<double, 3>> expected, got;
  for (int f : m.vf[u]) {
    for (int x : m.F[f]) {
      if (x != u) expected.insert({m.V[x].x(), m.V[x].y(), m.V[x].z()});
    }
  }
  for (int x : ring) got.insert({m.V[x].x(), m.V[x].y(), m.V[x].z()});
  EXPECT_EQ(got, expected);
  EXPECT_EQ(ring.size(), expected.size()) << "a neighbour listed twice";
  EXPECT_EQ(std::count(ring.begin(), ring.end(), u), 0);
  EXPECT_EQ(std::count(ring.begin(), ring.end(), v), 0);
  expect_closed(now, 2);
}

TEST(CollapseMeshJoin, JoinedHalvesAreTheCollapsesMadeInOneMesh) {
  const Mesh sphere = test::make_octahedron_sphere(3);
  const CageHalves h = split_in_halves(sphere, 0.05);
  // Each half collapses the edges, in face order, whose stars lie inside its region; the whole
  // mesh makes the same collapses one half after the other.
  auto inside = [](const CollapseMesh& m, const Region& r, int u, int v) {
    for (int end : {u, v}) {
      for (int f : m.vf[end]) {
        for (int x : m.F[f]) {
          if (!r.holds(m.V[x])) return false;
        }
      }
    }
    return true;
  };
  CollapseMesh side[2] = {CollapseMesh(sphere), CollapseMesh(sphere)};
  CollapseMesh whole(sphere);
  whole.rebuild_tree();
  for (CollapseMesh& m : side) m.rebuild_tree();
  for (int s = 0; s < 2; ++s) {
    int made = 0;
    for (size_t f = 0; f < sphere.F.size() && made < 6; ++f) {
      if (!side[s].alive[f]) continue;
      const int u = side[s].F[f][0], v = side[s].F[f][1];
      if (!inside(side[s], h.region[s], u, v)) continue;
      if (!h.region[s].holds(0.5 * (side[s].V[u] + side[s].V[v]))) continue;
      if (collapse_to_middle(side[s], u, v)) {
        ASSERT_TRUE(collapse_to_middle(whole, u, v));
        ++made;
      }
    }
    ASSERT_EQ(made, 6);
  }
  const CollapseMesh joined(sphere, side[0], side[1], h.region[1]);
  expect_consistent(joined);
  EXPECT_EQ(joined.face_count, whole.face_count);
  const Mesh a = joined.compact(), b = whole.compact();
  EXPECT_EQ(a.F, b.F);
  EXPECT_EQ(a.V, b.V);
  expect_closed(a, 2);
}

}  // namespace
}  // namespace autocage
