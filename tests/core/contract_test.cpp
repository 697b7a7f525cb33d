#include "core/contract.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <functional>

#include "contract_runs.h"
#include "core/geometry.h"
#include "core/mesh_io.h"
#include "core/pipeline.h"
#include "test_meshes.h"

namespace autocage {
namespace {

struct Contraction {
  ContractState state;
  std::vector<double> energies;
};

// kClearance (pipeline.h): the pipeline's clearance with no budget, relative to the diagonal.

Contraction contract_all(const Mesh& model, const Mesh& net, const ContractOptions& options,
                         double clearance = kClearance) {
  const double diagonal = bounding_box(model.V).diagonal();
  TriangleBvh bvh(model);
  Contraction run{contract_begin(net, bvh, options, diagonal, clearance), {}};
  run.energies.push_back(run.state.energy);
  while (!run.state.converged) {
    run.energies.push_back(contract_step(run.state, bvh, options, diagonal, clearance).energy);
  }
  return run;
}

// Every step of a contraction, for comparing two runs exactly. `fresh`: each step starts from an
// empty cache, so every vertex is evaluated in full. `edit` may change the state between steps.
struct Trace {
  std::vector<ContractStepResult> steps;
  Mesh net;
};

Trace trace_contraction(const Mesh& model, const Mesh& net, const ContractOptions& options,
                        double clearance, bool fresh,
                        const std::function<void(ContractState&)>& edit = nullptr) {
  const double diagonal = bounding_box(model.V).diagonal();
  TriangleBvh bvh(model);
  ContractState state = contract_begin(net, bvh, options, diagonal, clearance);
  Trace trace;
  while (!state.converged) {
    if (edit) edit(state);
    if (fresh) state.cache = ContractCache{};
    trace.steps.push_back(contract_step(state, bvh, options, diagonal, clearance));
  }
  trace.net = state.net;
  return trace;
}

void expect_same_run(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].energy, b.steps[i].energy) << "step " << i;
    EXPECT_EQ(a.steps[i].moved, b.steps[i].moved) << "step " << i;
    EXPECT_EQ(a.steps[i].blocked, b.steps[i].blocked) << "step " << i;
    EXPECT_EQ(a.steps[i].rejected, b.steps[i].rejected) << "step " << i;
  }
  ASSERT_EQ(a.net.V.size(), b.net.V.size());
  for (size_t v = 0; v < a.net.V.size(); ++v) EXPECT_EQ(a.net.V[v], b.net.V[v]) << "vertex " << v;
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
      count +=
          triangles_intersect(m.V[a[0]], m.V[a[1]], m.V[a[2]], m.V[b[0]], m.V[b[1]], m.V[b[2]]);
    }
  }
  return count;
}

void expect_valid_cage(const Mesh& model, const Mesh& cage, double clearance) {
  TriangleBvh model_bvh(model);
  for (const Tri& t : cage.F) {
    ASSERT_FALSE(
        model_bvh.triangle_within(cage.V[t[0]], cage.V[t[1]], cage.V[t[2]], clearance * 0.999));
  }
  TriangleBvh cage_bvh(cage);
  for (const Vec3& v : model.V) ASSERT_NEAR(cage_bvh.winding_number(v), 1.0, 1e-6);
  EXPECT_EQ(intersecting_pairs(cage), 0);
  EXPECT_GT(signed_volume(cage), 0);
}

TEST(Contract, EnergyIsTheNeighbourBoxCentreDistance) {
  // One vertex with neighbours at +-1 on each axis: E = 6 alpha at the centre, more elsewhere.
  Mesh m = test::make_octahedron_sphere(0, 1);
  m.V.push_back(Vec3::Zero());
  std::vector<std::vector<int>> nb(7);
  nb[6] = {0, 1, 2, 3, 4, 5};
  EXPECT_NEAR(net_energy(m, nb, 2.0), 2.0 * 6, 1e-12);
  m.V[6] = Vec3(0.5, 0, 0);
  EXPECT_NEAR(net_energy(m, nb, 1.0), 0.25 + 2.25 + 4, 1e-12);
}

TEST(Contract, ShrinksOntoSphereAndStaysValid) {
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 1.0, 12);
  const Mesh net = test::make_octahedron_sphere(3, 1.6);
  ContractOptions options;
  const Contraction run = contract_all(model, net, options);
  EXPECT_LT(run.energies.back(), run.energies.front());
  EXPECT_LT(signed_volume(run.state.net), 0.5 * signed_volume(net));
  EXPECT_LT(signed_volume(run.state.net), 1.5 * signed_volume(model));
  expect_valid_cage(model, run.state.net, kClearance * bounding_box(model.V).diagonal());
}

TEST(Contract, WrapsNonConvexShapes) {
  for (const Mesh& model : {test::make_l_shape(), test::make_torus(1.0, 0.35, 24, 12)}) {
    const Aabb box = bounding_box(model.V);
    const Mesh net = test::make_octahedron_sphere(3, 0.75 * box.diagonal(), box.center());
    ContractOptions options;
    const Contraction run = contract_all(model, net, options);
    EXPECT_LT(run.energies.back(), 0.5 * run.energies.front());
    expect_valid_cage(model, run.state.net, kClearance * box.diagonal());
  }
}

TEST(Contract, PaperRuleShrinksTheNet) {
  // The paper's rule tests each vertex's edges with its neighbours where they were, so moves made
  // together may still cross the model: only the shrinking is asserted here.
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 1.0, 12);
  const Mesh net = test::make_octahedron_sphere(3, 1.6);
  ContractOptions options;
  options.collision = Collision::Paper;
  const Contraction run = contract_all(model, net, options);
  EXPECT_LT(run.energies.back(), 0.5 * run.energies.front());
  EXPECT_LT(signed_volume(run.state.net), 0.5 * signed_volume(net));
}

TEST(Contract, ReusedChoicesGiveTheFullEvaluationsResult) {
  // Vertices whose neighbourhood did not move keep their choice instead of choosing again; the
  // run must be the one that evaluates every vertex at every step, to the last bit.
  for (const auto& [model, options] : test::contract_runs()) {
    const Mesh net = test::net_around(model);
    const Trace cached = trace_contraction(model, net, options, test::kRunClearance, false);
    const Trace full = trace_contraction(model, net, options, test::kRunClearance, true);
    EXPECT_GT(cached.steps.size(), 20u);
    int halved = 0;
    for (const auto& st : cached.steps) halved += st.halved;
    EXPECT_EQ(halved, 2);
    expect_same_run(cached, full);
  }
}

TEST(Contract, CacheNoticesPositionsChangedBetweenSteps) {
  // A viewer may hand a state back with other positions: here every 7th step the net goes back
  // to where it was a few steps before, and vertex 0 moves a little outward.
  const Mesh model = test::make_torus(1.0, 0.35, 24, 12);
  const Mesh net = test::net_around(model);
  ContractOptions options;
  auto edit = [saved = std::vector<Vec3>()](ContractState& s) mutable {
    if (s.iteration % 7 == 3) saved = s.net.V;
    if (s.iteration % 7 == 6 && !saved.empty()) {
      s.net.V = saved;
      s.net.V[0] *= 1.01;
    }
  };
  const Trace cached = trace_contraction(model, net, options, kClearance, false, edit);
  const Trace full = trace_contraction(model, net, options, kClearance, true, edit);
  expect_same_run(cached, full);
}

TEST(Contract, ResultsDoNotDependOnTheThreadCount) {
  const int threads = omp_get_max_threads();
  for (const auto& [model, options] : test::contract_runs()) {
    const Mesh net = test::net_around(model);
    omp_set_num_threads(1);
    const Trace one = trace_contraction(model, net, options, test::kRunClearance, false);
    omp_set_num_threads(2);
    const Trace two = trace_contraction(model, net, options, test::kRunClearance, false);
    omp_set_num_threads(threads);
    expect_same_run(one, two);
  }
}

TEST(Contract, IterationCapStopsTheLoop) {
  const Mesh model = test::make_uv_sphere(Vec3::Zero(), 1.0, 8);
  ContractOptions options;
  options.max_iter = 5;
  const Contraction run = contract_all(model, test::make_octahedron_sphere(2, 1.6), options);
  EXPECT_EQ(run.state.iteration, 5);
}

TEST(Contract, UndoneMovesWaitUntilTheirNeighbourhoodChanges) {
  // The mushroom's cap is a thin open sheet: the shell's net wraps both sides of it close
  // together, and many moves that pass on their own are undone by the joint check. Such a move
  // is not made again while the vertex, its ring and delta stay as they were, so the joint check
  // stops undoing the same moves every iteration.
  PipelineOptions o;
  o.faces = 300;
  o.decimation = Decimation::Hull;
  Pipeline p(read_mesh(AUTOCAGE_ASSETS "/mushroom.off"), o);
  p.run_to(Stage::Net);
  // More iterations than the pipeline's cap, so that the sheet's two sides come together.
  ContractOptions options = contraction_options(o);
  options.max_iter = 30;
  const double diagonal = bounding_box(p.model().V).diagonal();
  ContractState state =
      contract_begin(*p.state().net, p.model_bvh(), options, diagonal, clearance_of(o));
  const NetTopology& topo = *state.topology;
  auto ring_sum = [&](const std::vector<Vec3>& V, int v) {
    Vec3 s = V[v];
    for (int j : topo.neighbours[v]) s += V[j];
    return s;
  };
  long moved = 0, undone = 0, waits = 0;
  while (!state.converged) {
    const std::vector<Vec3> before = state.net.V;
    const std::vector<Vec3> waiting = state.undone_at;
    const bool same_step = state.undone_step == state.step;  // else the waits are forgotten
    const ContractStepResult r =
        contract_step(state, p.model_bvh(), options, diagonal, clearance_of(o));
    moved += r.moved;
    undone += r.rejected;
    if (waiting.size() != before.size() || !same_step) continue;
    for (size_t v = 0; v < before.size(); ++v) {
      if (std::isnan(waiting[v].x())) continue;
      if (ring_sum(before, static_cast<int>(v)) != waiting[v]) continue;
      ++waits;
      EXPECT_EQ(state.net.V[v], before[v]) << "vertex " << v << " moved while waiting";
    }
  }
  EXPECT_GT(waits, 100) << moved << " moves made, " << undone << " undone";
  // Retried every iteration, undone moves outnumbered the moves made about 3 to 1.
  EXPECT_LT(undone, moved) << moved << " moves made, " << undone << " undone";
  expect_valid_cage(p.model(), state.net, clearance_of(o) * diagonal);
}

}  // namespace
}  // namespace autocage
