// Checks 6 and 7 of the cage (docs/cage-quality.md): the model's vertices, and random points of
// its surface, strictly inside the cage.
#pragma once

#include <cstdint>
#include <vector>

#include "core/bvh.h"
#include "core/check.h"

namespace autocage::cage_check {

enum class Where { Inside, OnSurface, Outside };

/// The absolute tolerances of the inside tests.
struct InsideTolerances {
  double on_surface;    // a point this near the cage is on it (not inside)
  double near_surface;  // nearer than this the rays' parity is not trusted: the winding number is
  double rounding;      // above the rounding of a distance, a box centre or a radius
};
/// Those of a model whose bbox diagonal is `diagonal`: 1e-10 and 1e-6 of it.
InsideTolerances inside_tolerances(double diagonal, double rounding);

/// `count` random points of the mesh's surface, uniform by area; the same seed gives the same
/// points on every platform and thread count. None if the mesh has no area.
std::vector<Vec3> sample_surface(const Mesh& mesh, int count, uint32_t seed);

/// Where the model's points are (ModelPoint numbering: vertices, then samples), and what locating
/// them learned of their distances to the cage.
struct ModelSides {
  bool by_pieces = false;    // located by the model's pieces: every point is inside
  std::vector<Where> where;  // by point; all Inside where the cage's edges do not pair up
  std::vector<double> dist;  // exact distance to the cage, or NaN where only bounded
  // Where dist is NaN after a point-by-point pass, the point's distance is in [lower, upper]
  // (empty when located by pieces).
  std::vector<double> lower, upper;
};

/// Locates the model's vertices and `samples` against the cage (cage_bvh over it). closed: the
/// cage's edges pair up (else nothing is located, and every point counts as inside). surface_min:
/// the distance between the surfaces (measure_contact), which decides whether the model's pieces
/// may stand for their points.
ModelSides locate_model_points(const Mesh& model, const std::vector<Vec3>& samples,
                               const TriangleBvh& cage_bvh, bool closed, double surface_min,
                               const InsideTolerances& tolerances);

/// Fills out's samples, vertices_outside, vertices_on_boundary and samples_outside.
void count_points_outside(const Mesh& model, const std::vector<Vec3>& samples,
                          const ModelSides& sides, CageCheck& out);

}  // namespace autocage::cage_check
