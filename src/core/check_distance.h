// The distances between the cage and the model that the check measures (docs/cage-quality.md):
// Hausdorff both ways and the mean distance cage->model. All absolute.
#pragma once

#include <vector>

#include "core/bvh.h"
#include "core/check_inside.h"
#include "core/check_internal.h"

namespace autocage::cage_check {

/// The distance from each of the cage's vertices to the model (model_bvh's mesh).
std::vector<double> vertex_distances(const Mesh& cage, const TriangleBvh& model_bvh);

/// What the search cage->model found.
struct CageDistances {
  double farthest = -kInf;  // largest distance found: within the tolerance below the true one
  double mean = kNaN;       // area-weighted, over the final pieces' centroids
  double nearest = kInf;    // smallest distance found (an upper bound on the surfaces' distance)
};

/// The Hausdorff distance cage->model, never above the true one and at most `tolerance` below it,
/// and the mean distance over about `target` pieces of equal area. The model has faces. rounding:
/// above the rounding of a distance.
CageDistances measure_cage_to_model(const Mesh& cage, const TriangleBvh& model_bvh, int target,
                                    double tolerance, double rounding);

/// What the distances of the model's points to the cage came to.
struct ModelDistances {
  double farthest = -kInf;  // the largest distance measured
  double nearest = kInf;    // the smallest distance measured
};

/// From what locating the model's points found (sides, over the model's vertices and `samples`),
/// and, if `farthest`, after measuring exactly every point that may be the farthest: then
/// ModelDistances::farthest is the Hausdorff distance model->cage over those points, exactly.
/// Fills sides.dist where it measures.
ModelDistances measure_model_to_cage(const Mesh& model, const std::vector<Vec3>& samples,
                                     const TriangleBvh& cage_bvh, double rounding, bool farthest,
                                     ModelSides& sides);

}  // namespace autocage::cage_check
