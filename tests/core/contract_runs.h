// Contractions shared by the tests that compare or explain them: small models built in code, each
// with the options of one collision rule, and the net they start from.
#pragma once

#include <utility>
#include <vector>

#include "core/contract.h"
#include "core/mesh.h"

namespace autocage {
namespace test {

/// The clearance of the runs, relative to the model's diagonal: as coarse as their step.
constexpr double kRunClearance = 0.01;

/// Strict with attraction (a torus), strict without (an L shape) and the paper's rule (a sphere).
/// Coarse steps keep them short; each still halves delta twice.
std::vector<std::pair<Mesh, ContractOptions>> contract_runs();

/// An octahedron sphere (level 3) about the model's box centre, of 0.6 its diagonal in radius:
/// a net that holds the model.
Mesh net_around(const Mesh& model);

}  // namespace test
}  // namespace autocage
