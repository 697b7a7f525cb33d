#include "core/contract.h"

#include <gtest/gtest.h>

#include "core/geometry.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// A sphere of radius r made of an octahedron subdivided `levels` times and projected.
Mesh octasphere(double r, int levels) {
  Mesh m;
  m.V = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  m.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int i = 0; i < levels; ++i) m = subdivide_midpoint(m);
  for (Vec3& v : m.V) v = r * v.normalized();
  return m;
}

struct Contraction {
  ContractState state;
  std::vector<double> energies;
};

Contraction contract_all(const Mesh& model, const Mesh& net, const ContractOptions& options) {
  const double diagonal = bounding_box(model.V).diagonal();
  TriangleBvh bvh(model);
  Contraction run{contract_begin(net, bvh, options, diagonal), {}};
  run.energies.push_back(run.state.energy);
  while (!run.state.converged) {
    run.energies.push_back(contract_step(run.state, bvh, options, diagonal).energy);
  }
  return run;
}

// Every non-adjacent pair of faces is disjoint (brute force).
int intersecting_pairs(const Mesh& m) {
  int count = 0;
  for (size_t f = 0; f < m.F.size(); ++f) {
    for (size_t g = f + 1; g < m.F.size(); ++g) {
      const Tri &a = m.F[f], &b = m.F[g];
      bool adjacent = false;
      for (int i : a)
        for (int j : b) adjacent |= i == j;
      if (adjacent) continue;
      count += triangles_intersect(m.V[a[0]], m.V[a[1]], m.V[a[2]], m.V[b[0]], m.V[b[1]], m.V[b[2]]);
    }
  }
  return count;
}

void expect_valid_cage(const Mesh& model, const Mesh& cage, double clearance) {
  TriangleBvh model_bvh(model);
  for (const Tri& t : cage.F) {
    ASSERT_FALSE(model_bvh.triangle_within(cage.V[t[0]], cage.V[t[1]], cage.V[t[2]], clearance * 0.999));
  }
  TriangleBvh cage_bvh(cage);
  for (const Vec3& v : model.V) ASSERT_NEAR(cage_bvh.winding_number(v), 1.0, 1e-6);
  EXPECT_EQ(intersecting_pairs(cage), 0);
  EXPECT_GT(signed_volume(cage), 0);
}

TEST(Contract, EnergyIsTheNeighbourBoxCentreDistance) {
  // One vertex with neighbours at +-1 on each axis: E = 6 alpha at the centre, more elsewhere.
  Mesh m = octasphere(1, 0);
  m.V.push_back(Vec3::Zero());
  std::vector<std::vector<int>> nb(7);
  nb[6] = {0, 1, 2, 3, 4, 5};
  EXPECT_NEAR(net_energy(m, nb, 2.0), 2.0 * 6, 1e-12);
  m.V[6] = Vec3(0.5, 0, 0);
  EXPECT_NEAR(net_energy(m, nb, 1.0), 0.25 + 2.25 + 4, 1e-12);
}

TEST(Contract, ShrinksOntoSphereAndStaysValid) {
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 1.0, 12);
  const Mesh net = octasphere(1.6, 3);
  ContractOptions options;
  const Contraction run = contract_all(model, net, options);
  EXPECT_LT(run.energies.back(), run.energies.front());
  EXPECT_LT(signed_volume(run.state.net), 0.5 * signed_volume(net));
  EXPECT_LT(signed_volume(run.state.net), 1.5 * signed_volume(model));
  expect_valid_cage(model, run.state.net, options.clearance * bounding_box(model.V).diagonal());
}

TEST(Contract, WrapsNonConvexShapes) {
  for (const Mesh& model : {test::make_l_shape(), test::make_torus(1.0, 0.35, 24, 12)}) {
    const Aabb box = bounding_box(model.V);
    Mesh net = octasphere(0.75 * box.diagonal(), 3);
    for (Vec3& v : net.V) v += box.center();
    ContractOptions options;
    const Contraction run = contract_all(model, net, options);
    EXPECT_LT(run.energies.back(), 0.5 * run.energies.front());
    expect_valid_cage(model, run.state.net, options.clearance * box.diagonal());
  }
}

TEST(Contract, PaperRuleShrinksTheNet) {
  // The paper's rule tests each vertex's edges with its neighbours where they were, so moves made
  // together may still cross the model: only the shrinking is asserted here.
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 1.0, 12);
  const Mesh net = octasphere(1.6, 3);
  ContractOptions options;
  options.collision = Collision::Paper;
  const Contraction run = contract_all(model, net, options);
  EXPECT_LT(run.energies.back(), 0.5 * run.energies.front());
  EXPECT_LT(signed_volume(run.state.net), 0.5 * signed_volume(net));
}

TEST(Contract, IterationCapStopsTheLoop) {
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 1.0, 8);
  ContractOptions options;
  options.max_iter = 5;
  const Contraction run = contract_all(model, octasphere(1.6, 2), options);
  EXPECT_EQ(run.state.iteration, 5);
}

}  // namespace
}  // namespace autocage
