// Stage 3 of Kanaya et al.: the convex hull (qhull, Barber et al.) of the leaf boxes' corners.
#pragma once

#include <vector>

#include "core/bv_tree.h"
#include "core/mesh.h"

namespace autocage {

/// Triangulated convex hull of points: closed, convex, faces counter-clockwise seen from outside,
/// coplanar and duplicate points merged, only hull vertices kept. Raises InputError("", "points
/// are flat: ...") if the points span less than three dimensions (relative to their extent), and
/// InputError for non-finite points; a qhull failure becomes autocage::Error. qhull prints
/// nothing.
Mesh convex_hull(const std::vector<Vec3>& points);

/// The pipeline's hull: convex_hull of the corners of the tree's leaf boxes, each box grown by
/// `grow` (absolute) on every side. The leaves touch the model; grown, the hull starts clear of
/// it, and a flat model still gets a solid hull.
Mesh leaf_hull(const BvTree& tree, double grow);

}  // namespace autocage
