// Stage 5 of Kanaya et al.: elastic contraction of the triangular net onto the model.
//
// Energy of net vertex x with 1-ring neighbours v_j (equation 1 of the paper):
//   E(x) = alpha * sum_{i=0..5} [ max_j (p(v_j) - p(x)) . e_i ]^2,   e_i = +-x, +-y, +-z.
// Each iteration every vertex evaluates its position and the 26 neighbouring grid positions at
// distance delta, and picks the lowest-energy one that passes collision detection; all moves are
// applied together (Jacobi). See contract.cpp for the stopping rule and the collision modes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/bvh.h"
#include "core/mesh.h"

namespace autocage {

enum class Collision {
  Strict,  // no cage triangle closer to the model than the clearance, no cage self-intersection
  Paper,   // the paper's rule: a net edge at the new position must not cross a model face
};

/// What an unset ContractOptions::attraction and ::max_iter mean for a contraction on its own (the
/// pipeline chooses its own, by the net: see pipeline.h).
constexpr double kDefaultAttraction = 1.0;
constexpr int kDefaultMaxIter = 4000;

struct ContractOptions {
  double alpha = 1.0;  // spring constant of equation 1 (scales E, not its minimiser)
  // beta: adds beta * d(x)^2, d the distance to the model, so the net is also drawn into
  // concavities (0: the paper's energy alone). Unset: automatic.
  std::optional<double> attraction = std::nullopt;
  double step = 0.005;      // delta, relative to the model's bbox diagonal
  double min_step = 0.001;  // delta is halved until it falls below this (relative)
  double threshold = 1e-4;  // a delta ends when E < threshold * E_start, or E stops falling by
                            // more than threshold * E_start over `patience` iterations
  int patience = 8;         // iterations without enough progress before delta is halved
  std::optional<int> max_iter =
      std::nullopt;  // cap on iterations over all deltas. Unset: automatic.
  Collision collision = Collision::Strict;
  // No move may make an angle of a triangle smaller than this, in degrees (0: no such test; the
  // strict mode's joint check does not look at angles).
  double min_angle_deg = 0;

  double attraction_or_default() const { return attraction.value_or(kDefaultAttraction); }
  int max_iter_or_default() const { return max_iter.value_or(kDefaultMaxIter); }
};

/// The net's connectivity, fixed during the contraction and shared between states.
struct NetTopology {
  std::vector<std::vector<int>> neighbours;  // per vertex, its 1-ring (sorted)
  std::vector<std::vector<int>> faces;       // per vertex, the faces that use it
};

/// What an iteration leaves for the next one, so that only the vertices whose neighbourhood moved
/// are evaluated again: a vertex's choice depends only on its position, its 1-ring, delta and the
/// fixed model. Entries hold for the positions in `at` (choices only where flagged valid: a move
/// next to them makes them stale); contract_step compares `at` with the net
/// and with the parameters they were made with, so a state whose net was changed between steps
/// (or a cache from another run) only costs time, never correctness.
struct ContractCache {
  std::vector<Vec3> at;              // net positions at the end of the last step
  std::vector<signed char> dir;      // per vertex: grid direction chosen (-1: stay)
  std::vector<unsigned char> flags;  // per vertex: valid, blocked, model-tested (see contract.cpp)
  std::vector<double> room;          // per vertex: slack to the model (see contract_step)
  // per vertex and grid direction: the face (index into NetTopology::faces[v]) that came too
  // near the model with v moved there, -1: not known. Holds while v, that face and delta stay.
  std::vector<std::array<signed char, 26>> blocker;
  // per vertex and grid direction: bit i set when face i (of NetTopology::faces[v], i < 32)
  // passed the model test with v moved there. Holds while v, that face and delta stay.
  std::vector<std::array<uint32_t, 26>> clear;
  // per vertex and grid direction: the model triangle that a face (slot into NetTopology::faces[v])
  // last came within the clearance of with v moved there (face -1: none). A hint only, never
  // stale: when the net has moved since, that pair is tested first, and if it is still too near
  // the candidate is blocked without searching the model.
  struct Witness {
    int face = -1;
    int slot = 0;
  };
  std::vector<std::array<Witness, 26>> witness;
  std::vector<Vec3> closest;       // per vertex (attraction only): nearest model point to at[v]
  std::vector<double> closest_sq;  // and its squared distance
  // Over the net's faces, for the joint check; refitted to the net's positions before each use
  // rather than built again every iteration (its shape only affects the speed of the queries).
  TriangleBvh self;
  // What the entries depend on besides positions.
  const TriangleBvh* model = nullptr;
  const NetTopology* topology = nullptr;
  double step = 0, alpha = 0, attraction = 0, clearance = 0, diagonal = 0, min_angle_deg = 0;
  Collision collision = Collision::Strict;
};

/// The contraction in progress: positions evolve, connectivity is fixed.
struct ContractState {
  Mesh net;  // current positions of the net
  std::shared_ptr<const NetTopology> topology;
  double step = 0;           // current delta (absolute)
  int iteration = 0;         // iterations done
  double start_energy = -1;  // E at iteration 0
  double energy = -1;        // E now
  double best_energy = -1;   // lowest E seen at this delta
  int stall = 0;             // iterations at this delta without enough progress
  bool converged = false;
  // Vertices whose move the joint check undid wait: while delta and the positions of the vertex
  // and its 1-ring are as they were (their sum is kept; NaN: not waiting), the move is not made
  // again. Part of the state, not of the cache: it changes which moves are made.
  std::vector<Vec3> undone_at;
  double undone_step = 0;
  ContractCache cache;  // reused work (an empty cache is always correct)
};

struct ContractStepResult {
  double energy = 0;    // total energy after the step
  int moved = 0;        // vertices moved
  int blocked = 0;      // vertices whose best move collided with the model (per-vertex test)
  int rejected = 0;     // moves undone because moves together broke validity (strict)
  double max_move = 0;  // largest move (absolute)
  bool halved = false;  // delta was halved after this step
  bool converged = false;
};

/// Total energy of equation 1 over all vertices of `net`.
double net_energy(const Mesh& net, const std::vector<std::vector<int>>& neighbours, double alpha);

/// The total energy the contraction minimises: equation 1 plus the attraction term.
double contraction_energy(const Mesh& net, const NetTopology& topology, const TriangleBvh& model,
                          const ContractOptions& options);

/// Sets up the contraction of `net` around the model. diagonal: the model's bbox diagonal;
/// clearance: the least distance a move may leave between the net and the model, relative to the
/// diagonal (strict collision).
ContractState contract_begin(const Mesh& net, const TriangleBvh& model,
                             const ContractOptions& options, double diagonal, double clearance);

/// One Jacobi iteration. `model` is the BVH over the model's triangles; diagonal and clearance as
/// for contract_begin.
ContractStepResult contract_step(ContractState& state, const TriangleBvh& model,
                                 const ContractOptions& options, double diagonal, double clearance);

// Explaining the contraction, for teaching: the same choice, energies and collision tests that
// contract_step makes, for one vertex or per vertex, made again from scratch for a state.

/// What the per-vertex collision test made of a candidate position.
enum class CandidateVerdict {
  Chosen,        // the lowest-energy candidate that lowers E and passes: where the vertex goes
  Passes,        // passes, but is not chosen (a lower one passed first, or it does not lower E)
  CrossesModel,  // Collision::Paper: an edge from it to a ring vertex crosses a model face
  TooNear,       // Collision::Strict: a face of the vertex would come within the clearance
  Folds,         // Collision::Strict: a face of the vertex would be degenerate or turn over
};
/// "chosen", "passes", "crosses the model", "closer than the clearance", "folds the net".
const char* verdict_name(CandidateVerdict verdict);

/// One of the 27 positions a vertex ranks in an iteration.
struct Candidate {
  int direction = -1;  // its grid direction d (x + delta * d), 0..25; -1: staying at x
  Vec3 position = Vec3::Zero();
  double spring = 0;      // equation 1 there
  double attraction = 0;  // beta * |p - a|^2, a the model point nearest x (0 without attraction)
  double total = 0;       // spring + attraction: what the candidates are ranked by
  bool improves = false;  // lowers the vertex's total by more than rounding: only these are tried
  CandidateVerdict verdict = CandidateVerdict::Passes;
};

/// Why vertex x moves as it does in the next iteration from a state.
struct VertexExplanation {
  int vertex = -1;
  Vec3 position = Vec3::Zero();  // x
  double delta = 0;              // the step, absolute
  std::vector<int> ring;         // its 1-ring, the v_j of equation 1
  // The ring's bounding box: the six maxima of equation 1 are (hi - x) . e_i along the positive
  // axes and (x - lo) . e_i along the negative ones.
  Vec3 ring_lo = Vec3::Zero(), ring_hi = Vec3::Zero();
  bool attracts = false;
  Vec3 anchor = Vec3::Zero();            // with attraction: the model point nearest x
  std::array<Candidate, 27> candidates;  // [k]: grid direction k (0..25); [26]: staying at x
  int chosen = 26;                       // index into candidates of the chosen one
  // The move waits: the joint check undid it in this neighbourhood at this delta, so
  // contract_step does not make it again (ContractState::undone_at).
  bool waiting = false;
};

/// Vertex `vertex`'s 27 candidates from `state` (its net holds the positions), ranked and tested
/// by the code contract_step uses, from scratch: the chosen one is the move contract_step picks
/// for the vertex from that state (which its joint check may still undo). Arguments as for
/// contract_step; 0 <= vertex < #V.
VertexExplanation explain_vertex(const ContractState& state, const TriangleBvh& model,
                                 const ContractOptions& options, double diagonal,
                                 double relative_clearance, int vertex);

/// Why a vertex did not make its best move in an iteration.
enum class MoveRefusal {
  None,          // it took its best candidate, or no candidate lowers its energy
  CrossesModel,  // its best candidate was refused for this reason (it took a lesser one or
  TooNear,       // stayed), see CandidateVerdict
  Folds,         //
  Undone,        // the joint check undid its move: together with its neighbours' moves a face
                 // met the net or came within the clearance
  Waiting,       // its move waited: the joint check had undone it in this neighbourhood
};
/// "none", "crosses the model", "closer than the clearance", "folds the net", "undone by the
/// joint check", "waiting".
const char* refusal_name(MoveRefusal refusal);

/// What the iteration from `before` (its net holds the positions) to the positions `after` that
/// contract_step left did to each vertex, by choosing every move again as explain_vertex does.
std::vector<MoveRefusal> iteration_refusals(const ContractState& before, const Mesh& after,
                                            const TriangleBvh& model,
                                            const ContractOptions& options, double diagonal,
                                            double relative_clearance);

/// Each vertex's energy: equation 1 plus the attraction, the terms contraction_energy sums.
std::vector<double> vertex_energies(const Mesh& net, const NetTopology& topology,
                                    const TriangleBvh& model, const ContractOptions& options);

}  // namespace autocage
