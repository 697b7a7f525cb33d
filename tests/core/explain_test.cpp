// explain_vertex, iteration_refusals and vertex_energies against what contract_step does.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "contract_runs.h"
#include "core/contract.h"
#include "core/geometry.h"
#include "core/mesh_io.h"
#include "core/pipeline.h"
#include "test_meshes.h"

namespace autocage {
namespace {

// The runs to explain are contract_runs(), at their clearance.
constexpr double kClearance = test::kRunClearance;

bool is_refusal(CandidateVerdict v) {
  return v != CandidateVerdict::Chosen && v != CandidateVerdict::Passes;
}

TEST(Explain, ChoiceIsTheMoveContractStepMakes) {
  for (const auto& [model, options] : test::contract_runs()) {
    const double diagonal = bounding_box(model.V).diagonal();
    const TriangleBvh bvh(model);
    ContractState state =
        contract_begin(test::net_around(model), bvh, options, diagonal, kClearance);
    const int n = static_cast<int>(state.net.V.size());
    int steps = 0, moves = 0, undone = 0, waits = 0, refused = 0;
    while (!state.converged) {
      // A quarter of the vertices each step, in turn (all of them would take long).
      std::vector<VertexExplanation> explained(n);
      for (int v = steps % 4; v < n; v += 4) {
        explained[v] = explain_vertex(state, bvh, options, diagonal, kClearance, v);
      }
      const ContractState before = state;
      const ContractStepResult r = contract_step(state, bvh, options, diagonal, kClearance);
      const std::vector<MoveRefusal> refusals =
          iteration_refusals(before, state.net, bvh, options, diagonal, kClearance);
      int undone_here = 0;
      for (int v = 0; v < n; ++v) {
        const MoveRefusal why = refusals[v];
        const bool moved = state.net.V[v] != before.net.V[v];
        if (why == MoveRefusal::Undone) ++undone_here;
        if (why == MoveRefusal::Undone || why == MoveRefusal::Waiting) {
          EXPECT_FALSE(moved);
        }
        if (explained[v].vertex != v) continue;
        const VertexExplanation& e = explained[v];
        const Candidate& chosen = e.candidates[e.chosen];
        // The choice contract_step made for the vertex (its cache keeps it for the positions it
        // started from).
        ASSERT_EQ(state.cache.dir[v], chosen.direction) << "vertex " << v << " step " << steps;
        EXPECT_EQ(chosen.verdict, CandidateVerdict::Chosen);
        if (moved) {
          ++moves;
          EXPECT_EQ(state.net.V[v], chosen.position);
          EXPECT_FALSE(e.waiting);
        }
        // Every candidate below the chosen one that lowers the energy was refused.
        for (const Candidate& c : e.candidates) {
          if (c.improves && c.total < chosen.total) {
            EXPECT_TRUE(is_refusal(c.verdict));
          }
        }
        if (e.chosen != 26) {
          EXPECT_TRUE(chosen.improves);
        }
        EXPECT_EQ(e.candidates[26].position, before.net.V[v]);
        if (e.waiting) {
          EXPECT_EQ(why, MoveRefusal::Waiting);
          ++waits;
        } else if (e.chosen != 26 && !moved) {
          EXPECT_EQ(why, MoveRefusal::Undone);
        }
        if (why == MoveRefusal::CrossesModel || why == MoveRefusal::TooNear ||
            why == MoveRefusal::Folds) {
          ++refused;
        }
      }
      EXPECT_EQ(undone_here, r.rejected) << "step " << steps;
      undone += undone_here;
      ++steps;
    }
    EXPECT_GT(steps, 10);
    EXPECT_GT(moves, 0);
    EXPECT_GT(refused, 0) << "no move was ever refused: the comparison proves little";
    if (options.collision == Collision::Strict) {
      EXPECT_GT(undone + waits, 0) << "the joint check never undid a move";
    }
  }
}

TEST(Explain, EnergyTermsAddUpToTheContractionEnergy) {
  const auto all = test::contract_runs();
  const auto& [model, options] = all[0];
  const double diagonal = bounding_box(model.V).diagonal();
  const TriangleBvh bvh(model);
  const ContractState state =
      contract_begin(test::net_around(model), bvh, options, diagonal, kClearance);
  const std::vector<double> e = vertex_energies(state.net, *state.topology, bvh, options);
  const double sum = std::accumulate(e.begin(), e.end(), 0.0);
  EXPECT_NEAR(sum, contraction_energy(state.net, *state.topology, bvh, options), 1e-9 * sum);
  for (int v : {0, 7, 100}) {
    const VertexExplanation x = explain_vertex(state, bvh, options, diagonal, kClearance, v);
    const Candidate& stay = x.candidates[26];
    EXPECT_NEAR(stay.total, e[v], 1e-9 * e[v]);
    EXPECT_DOUBLE_EQ(stay.spring + stay.attraction, stay.total);
    // Equation 1 through the ring's box: (hi - x)^2 + (x - lo)^2 summed over the axes.
    const Vec3 hi = x.ring_hi - x.position, lo = x.position - x.ring_lo;
    EXPECT_NEAR(stay.spring, options.alpha * (hi.squaredNorm() + lo.squaredNorm()), 1e-12);
    for (int j : x.ring) {
      EXPECT_TRUE((state.net.V[j].array() >= x.ring_lo.array()).all());
      EXPECT_TRUE((state.net.V[j].array() <= x.ring_hi.array()).all());
    }
    EXPECT_TRUE(x.attracts);
    EXPECT_NEAR((x.anchor - x.position).squaredNorm() * options.attraction_or_default(),
                stay.attraction, 1e-9 * std::max(1.0, stay.attraction));
    // The 26 grid positions at delta around x.
    for (int k = 0; k < 26; ++k) {
      const Vec3 d = (x.candidates[k].position - x.position) / x.delta;
      EXPECT_NEAR(d.cwiseAbs().maxCoeff(), 1.0, 1e-9);
      EXPECT_EQ(x.candidates[k].direction, k);
    }
  }
}

// Through the pipeline: the contraction that made each iteration's state, explained, gives the
// positions that state holds, in the contraction and in the settle (the hull decimation's path
// has both).
TEST(Explain, PipelineContractionsExplainTheirIterations) {
  PipelineOptions options;
  options.faces = 200;
  options.decimation = Decimation::Hull;
  Pipeline p(read_mesh(AUTOCAGE_ASSETS "/bunny.obj"), options);
  p.run();
  int explained = 0;
  bool settle = false;
  for (size_t i = 1; i < p.history_size(); ++i) {
    if (p.report(i).iteration == 0) continue;
    const std::optional<ContractionAt> c = p.contraction_at(i - 1);
    ASSERT_TRUE(c) << "state " << i;
    const Mesh& after = *p.history(i).cage;
    ASSERT_EQ(after.V.size(), c->state.net.V.size());
    settle |= p.history(i).stage == Stage::Settle;
    const int n = static_cast<int>(after.V.size());
    for (int v = static_cast<int>(i) % 5; v < n; v += 5) {
      const VertexExplanation e =
          explain_vertex(c->state, p.model_bvh(), c->options, p.diagonal(), clearance_of(options), v);
      if (after.V[v] != c->state.net.V[v]) {
        EXPECT_EQ(after.V[v], e.candidates[e.chosen].position) << "state " << i << " vertex " << v;
        ++explained;
      }
    }
  }
  EXPECT_TRUE(settle);
  EXPECT_GT(explained, 100);
  EXPECT_FALSE(p.contraction_at(0));  // the model alone
}

// The shell keeps its cells; the hull decimation's states the collapses it tries next.
TEST(Explain, PipelineKeepsShellCellsAndNextCollapses) {
  PipelineOptions options;
  options.faces = 300;
  options.decimation = Decimation::Hull;
  Pipeline p(read_mesh(AUTOCAGE_ASSETS "/bunny.obj"), options);
  p.run_to(Stage::Shell);
  const PipelineState& shell = p.state();
  ASSERT_TRUE(shell.shell_cells);
  const ShellCells& cells = *shell.shell_cells;
  EXPECT_GT(cells.near.size(), 100u);
  EXPECT_EQ(static_cast<int>(cells.near.size() + cells.filled.size()),
            shell.shell_stats.solid_cells);
  // The shell's vertices are corners of the grid.
  for (const Vec3& v : shell.shell->V) {
    const Vec3 g = (v - cells.origin) / cells.size;
    EXPECT_NEAR((g - g.array().round().matrix()).norm(), 0.0, 1e-6);
  }
  p.run_to(Stage::Decimate);
  int states = 0, made = 0;
  while (p.state().stage == Stage::Decimate && !p.done()) {
    const PipelineState s = p.state();
    p.step();
    if (!s.next_collapses || s.next_collapses->empty()) continue;
    ++states;
    const std::vector<QueuedCollapse>& next = *s.next_collapses;
    EXPECT_LE(static_cast<int>(next.size()), kShownCollapses);
    for (const QueuedCollapse& c : next) EXPECT_GE(c.cost, 0.0);
    const QueuedCollapse& first = next.front();
    const auto a = std::find(s.cage->V.begin(), s.cage->V.end(), first.a);
    const auto b = std::find(s.cage->V.begin(), s.cage->V.end(), first.b);
    ASSERT_TRUE(a != s.cage->V.end() && b != s.cage->V.end());
    const std::optional<QueuedCollapse> priced = price_collapse(
        *s.cage, decimate_options(options, options.faces), static_cast<int>(a - s.cage->V.begin()),
        static_cast<int>(b - s.cage->V.begin()));
    ASSERT_TRUE(priced);
    // The same up to rounding: the cage as it stands lists the faces in another order.
    EXPECT_NEAR((priced->placement - first.placement).norm(), 0.0, 1e-9 * p.diagonal());
    EXPECT_NEAR(priced->cost, first.cost, 1e-9 * std::max(1.0, first.cost));
    // Unless it is refused, the next step makes it: its placement becomes a vertex.
    const Mesh& after = *p.history(p.cursor()).cage;
    made += std::find(after.V.begin(), after.V.end(), first.placement) != after.V.end();
  }
  EXPECT_GT(states, 5);
  EXPECT_GT(made, states / 2);
}

// The model-aware decimation's states show its next collapses too: edges of the cage as it
// stands, cheapest first, the first of them usually collapsed by the next step. The knot's shell is
// decimated in two halves at once, the cow's whole.
TEST(Explain, ModelAwareDecimationShowsItsNextCollapses) {
  for (const char* name : {"/knot.off", "/cow.off"}) {
    SCOPED_TRACE(name);
    PipelineOptions options;
    options.faces = std::string(name) == "/knot.off" ? 1000 : 300;
    options.decimation = Decimation::Model;
    Pipeline p(read_mesh(std::string(AUTOCAGE_ASSETS) + name), options);
    p.run_to(Stage::Decimate);
    int states = 0, made = 0;
    while (p.state().stage == Stage::Decimate && !p.done()) {
      const PipelineState s = p.state();
      p.step();
      if (!s.next_collapses || s.next_collapses->empty()) continue;
      ++states;
      const std::vector<QueuedCollapse>& next = *s.next_collapses;
      EXPECT_LE(static_cast<int>(next.size()), kShownCollapses);
      for (size_t i = 1; i < next.size(); ++i) EXPECT_LE(next[i - 1].cost, next[i].cost);
      for (const QueuedCollapse& c : next) {
        const auto a = std::find(s.cage->V.begin(), s.cage->V.end(), c.a);
        const auto b = std::find(s.cage->V.begin(), s.cage->V.end(), c.b);
        ASSERT_TRUE(a != s.cage->V.end() && b != s.cage->V.end());
        const int u = static_cast<int>(a - s.cage->V.begin());
        const int v = static_cast<int>(b - s.cage->V.begin());
        const bool edge = std::any_of(s.cage->F.begin(), s.cage->F.end(), [&](const Tri& t) {
          return std::count(t.begin(), t.end(), u) + std::count(t.begin(), t.end(), v) == 2;
        });
        EXPECT_TRUE(edge) << "not an edge of the cage";
      }
      // Unless it is refused, the next step collapses it: an end of the edge is gone (its new
      // vertex is placed when it is tried, so it may not be where it was priced).
      const Mesh& after = *p.history(p.cursor()).cage;
      const auto gone = [&](const Vec3& x) {
        return std::find(after.V.begin(), after.V.end(), x) == after.V.end();
      };
      made += gone(next.front().a) || gone(next.front().b);
    }
    EXPECT_GT(states, 5);
    // Most collapses this decimation tries are refused (too near the model), and a step of the
    // halves shares its collapses between them: a good part, not all.
    EXPECT_GT(made, states / 4);
  }
}

}  // namespace
}  // namespace autocage
