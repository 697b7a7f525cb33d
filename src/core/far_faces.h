// Where a cage is farthest from its model: its farthest point (its Hausdorff distance to the
// model), and the other faces with points nearly that far, by branch and bound over the faces
// split 1:4.
#pragma once

#include <vector>

#include "core/bvh.h"
#include "core/mesh.h"

namespace autocage {

struct FarFace {
  int face = -1;
  double distance = 0;  // of its farthest point found
  Vec3 at = Vec3::Zero();
};

/// The cage's farthest point from the model of `model` (its Hausdorff distance to the model) to
/// within `tolerance` (absolute), on the first face returned; then the other faces on which the
/// search found a point at least `fraction` of that far, farthest first, each with that point
/// (not searched further: a face's farthest point may be further than its figure). On a model so
/// degenerate that the search would split each face more than a few hundred times, it stops
/// there, its first figure then a lower bound.
std::vector<FarFace> farthest_faces(const Mesh& cage, const TriangleBvh& model, double fraction,
                                    double tolerance);

}  // namespace autocage
