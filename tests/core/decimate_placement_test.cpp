// The collapse placement's fast search (a simplex walk and a scan of the triples near its optimum)
// against the full enumeration of plane triples that defines its answer: the same point, bit for
// bit, on the stars of real meshes and on random and degenerate plane sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/bvh.h"
#include "core/collapse_placement.h"
#include "core/decimate.h"
#include "core/mesh.h"
#include "core/shell.h"
#include "test_meshes.h"

namespace autocage {
namespace {

struct Problem {
  std::vector<std::pair<Vec3, double>> planes;
  Vec3 g = Vec3::Zero(), mid = Vec3::Zero();
  double scale = 1;
  Vec3 fallbacks[3];
};

struct Tally {
  int problems = 0;
  int fast = 0;        // answered without trying every triple
  int empty = 0;       // with nothing outside every plane
  int empty_fast = 0;  // of those, answered without trying every triple
};

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), 24) == 0; }

// Both searches on `p`: the same feasibility and the same point.
void expect_same_answer(const Problem& p, Tally& tally, const std::string& what) {
  std::vector<PlacementPlane> planes;
  for (const auto& [normal, offset] : p.planes) planes.push_back({normal, offset});
  std::vector<size_t> tight;
  const CollapsePlacement by_triples =
      enumerate_collapse_placement(planes, p.g, p.mid, p.scale, p.fallbacks);
  const CollapsePlacement by_walk =
      solve_collapse_placement(planes, p.g, p.mid, p.scale, p.fallbacks, tight);
  const bool full = by_triples.feasible, fast = by_walk.feasible, enumerated = by_walk.every_triple;
  const Vec3 &w_full = by_triples.w, &w_fast = by_walk.w;
  ++tally.problems;
  if (!enumerated) ++tally.fast;
  if (!full) {
    ++tally.empty;
    if (!enumerated) ++tally.empty_fast;
  }
  ASSERT_EQ(full, fast) << what;
  if (full) {
    ASSERT_TRUE(same_bits(w_full, w_fast))
        << what << ": " << w_full.transpose() << " vs " << w_fast.transpose();
  }
}

// The program the decimation sets up for collapsing edge (u, v) of `m` (as price() does): the
// planes of the faces around u or v (near duplicates dropped), the volume gradient of the new
// fan about the midpoint, the edge's ends and midpoint as fallbacks.
Problem edge_problem(const Mesh& m, const std::vector<std::vector<int>>& vf, int u, int v,
                     double diagonal) {
  Problem p;
  p.mid = 0.5 * (m.V[u] + m.V[v]);
  p.scale = std::max((m.V[u] - m.V[v]).norm(), 1e-12 * diagonal);
  p.fallbacks[0] = m.V[u];
  p.fallbacks[1] = m.V[v];
  p.fallbacks[2] = p.mid;
  std::vector<int> around = vf[u];
  for (int f : vf[v]) {
    if (std::find(around.begin(), around.end(), f) == around.end()) around.push_back(f);
  }
  for (int f : around) {
    const Tri& t = m.F[f];
    const Vec3 &a = m.V[t[0]], &b = m.V[t[1]], &c = m.V[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() > 0) {
      const Vec3 unit = n / n.norm();
      const double d = unit.dot(a);
      bool duplicate = false;
      for (const auto& [pn, pd] : p.planes) {
        duplicate = duplicate || (pn.dot(unit) > 1 - 1e-10 && std::abs(pd - d) < 1e-9 * diagonal);
      }
      if (!duplicate) p.planes.push_back({unit, d});
    }
    const bool has_u = t[0] == u || t[1] == u || t[2] == u;
    const bool has_v = t[0] == v || t[1] == v || t[2] == v;
    if (has_u && has_v) continue;
    const int k = (t[0] == u || t[0] == v) ? 0 : (t[1] == u || t[1] == v) ? 1 : 2;
    p.g += (m.V[t[(k + 1) % 3]] - p.mid).cross(m.V[t[(k + 2) % 3]] - p.mid) / 6.0;
  }
  return p;
}

void expect_same_on_every_edge(const Mesh& m, Tally& tally, const std::string& name) {
  const auto vf = vertex_faces(m);
  const double diagonal = bounding_box(m.V).diagonal();
  for (const auto& e : unique_edges(m)) {
    expect_same_answer(edge_problem(m, vf, e[0], e[1], diagonal), tally,
                       name + " edge " + std::to_string(e[0]) + "-" + std::to_string(e[1]));
    if (::testing::Test::HasFatalFailure()) return;
  }
}

// A sphere whose vertices are pushed in and out at random: convex and concave edges.
Mesh bumpy_sphere(unsigned seed, double bump, const Vec3& center) {
  Mesh m = test::make_octahedron_sphere(3, 1.0, center);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> radial(1 - bump, 1 + bump);
  for (Vec3& x : m.V) x = center + radial(rng) * (x - center);
  return m;
}

TEST(DecimatePlacement, StarsOfRealMeshesGetTheEnumerationsPoint) {
  Tally tally;
  for (const std::string& name : test::asset_names()) {
    expect_same_on_every_edge(test::read_asset(name), tally, name);
  }
  // The stars the decimation meets: an offset shell, and the shell half decimated.
  const Mesh bunny = test::read_asset("bunny.obj");
  const Mesh shell = offset_shell(TriangleBvh(bunny), bounding_box(bunny.V).diagonal(), {});
  expect_same_on_every_edge(shell, tally, "shell");
  DecimateOptions half;
  half.faces = static_cast<int>(shell.F.size() / 2);
  expect_same_on_every_edge(decimate_cage(shell, half), tally, "decimated shell");
  expect_same_on_every_edge(bumpy_sphere(1, 0.15, Vec3::Zero()), tally, "bumpy sphere");
  // Far from the origin the offsets dwarf the edges (the tolerances grow with them).
  expect_same_on_every_edge(bumpy_sphere(2, 0.15, Vec3(3e3, -2e3, 1e3)), tally, "far sphere");
  expect_same_on_every_edge(test::make_torus(2, 0.7, 24, 12), tally, "torus");
  // The searches were compared, not only the fallback with itself.
  EXPECT_GT(tally.fast, tally.problems / 10) << tally.fast << " of " << tally.problems;
}

// Random stars of edge (u, v) = (0, 1), seen from above: u at x = -1/2, v at x = 1/2, a ring of
// points around them at random heights, the faces counter-clockwise from +z. The higher the
// ring's bumps, the more the star folds, up to leaving nothing outside every plane; the walk
// then starts at an end of the edge below some planes.
TEST(DecimatePlacement, RandomStarsOfAnEdgeGetTheEnumerationsPoint) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  Tally tally;
  for (int trial = 0; trial < 3000; ++trial) {
    const double bump = trial % 3 == 0 ? 0.05 : trial % 3 == 1 ? 0.4 : 1.5;
    const Vec3 offset = trial % 7 == 0 ? Vec3(2e3, 1e3, -3e3) : Vec3::Zero();
    Mesh m;
    m.V = {Vec3(-0.5, 0, 0.1 * bump * unit(rng)), Vec3(0.5, 0, 0.1 * bump * unit(rng))};
    // Ring points by angle: a (pi / 2), the u side, b (3 pi / 2), the v side.
    const int side_u = 2 + trial % 5, side_v = 2 + (trial / 5) % 5;
    std::vector<int> ring_u, ring_v;  // from a to b, from b to a, both counter-clockwise
    auto ring_point = [&](double angle) {
      const double radius = 1 + 0.3 * unit(rng);
      m.V.emplace_back(radius * std::cos(angle), radius * std::sin(angle), bump * unit(rng));
      return static_cast<int>(m.V.size()) - 1;
    };
    const int a = ring_point(M_PI / 2);
    ring_u.push_back(a);
    for (int k = 1; k < side_u; ++k) ring_u.push_back(ring_point(M_PI / 2 + M_PI * k / side_u));
    const int b = ring_point(3 * M_PI / 2);
    ring_u.push_back(b);
    ring_v.push_back(b);
    for (int k = 1; k < side_v; ++k) ring_v.push_back(ring_point(3 * M_PI / 2 + M_PI * k / side_v));
    ring_v.push_back(a);
    m.F = {{1, a, 0}, {0, b, 1}};
    for (size_t k = 0; k + 1 < ring_u.size(); ++k) m.F.push_back({0, ring_u[k], ring_u[k + 1]});
    for (size_t k = 0; k + 1 < ring_v.size(); ++k) m.F.push_back({1, ring_v[k], ring_v[k + 1]});
    // Small and large stars: the tolerances scale with the edge.
    const double size = trial % 11 == 4 ? 1e-3 : trial % 11 == 5 ? 50 : 1;
    for (Vec3& x : m.V) x = size * x + offset;
    Problem p = edge_problem(m, vertex_faces(m), 0, 1, bounding_box(m.V).diagonal());
    // A plane facing down far below the star: a gently bumped star then leaves nothing outside.
    if (trial % 4 == 3) p.planes.push_back({Vec3(0, 0, -1), 2 * size - offset.z()});
    expect_same_answer(p, tally, "star " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(tally.fast, tally.problems / 10) << tally.fast << " of " << tally.problems;
  // The proof that nothing is outside every plane was put to the test.
  EXPECT_GT(tally.empty_fast, 100) << tally.empty_fast << " of " << tally.empty;
}

// Random stars: planes whose normals lean towards +z around the origin, a gradient up +z, with
// near-ties, repeated normals, many planes through one point and folds (half the normals turned
// down) mixed in.
TEST(DecimatePlacement, RandomAndDegeneratePlaneSetsGetTheEnumerationsPoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  Tally tally;
  for (int trial = 0; trial < 3000; ++trial) {
    Problem p;
    const int n = 5 + trial % 12;
    const int kind = trial % 5;
    p.g = Vec3(0.3 * unit(rng), 0.3 * unit(rng), 1);
    for (int m = 0; m < n; ++m) {
      Vec3 normal(unit(rng), unit(rng), 0.3 + std::abs(unit(rng)));
      if (kind == 1 && m % 3 == 0) normal = Vec3(0, 0, 1);  // flat optimum: ties
      if (kind == 2 && m > 0 && m % 2 == 0) normal = p.planes[m - 1].first + 1e-7 * Vec3::Ones();
      normal.normalize();
      Vec3 through(0.3 * unit(rng), 0.3 * unit(rng), 0.1 * unit(rng));
      if (kind == 3) through = Vec3(0.01, 0.02, 0.03);  // all through one point: degenerate
      if (kind == 4 && m % 2 == 1) normal = -normal;    // folded: often nothing is outside all
      p.planes.push_back({normal, normal.dot(through)});
    }
    if (kind == 1) p.g = Vec3(0, 0, 1);
    p.fallbacks[0] = Vec3(-0.5, 0, 0.3);
    p.fallbacks[1] = Vec3(0.5, 0, 0.3);
    p.fallbacks[2] = Vec3(0, 0, 0.3);
    expect_same_answer(p, tally, "trial " + std::to_string(trial));
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(tally.empty, 100);  // the proof that nothing is outside every plane was put to the test
  EXPECT_GT(tally.fast, tally.problems / 10) << tally.fast << " of " << tally.problems;
}

}  // namespace
}  // namespace autocage
