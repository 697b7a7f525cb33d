// Stage 3 of Kanaya et al.: the convex hull (qhull, Barber et al.) of the leaf boxes' corners.
#pragma once

#include <vector>

#include "core/mesh.h"

namespace autocage {

/// Triangulated convex hull of points: closed, convex, faces counter-clockwise seen from outside,
/// coplanar and duplicate points merged, only hull vertices kept. Raises InputError("", "points
/// are flat: ...") if the points span less than three dimensions (relative to their extent), and
/// InputError for non-finite points; a qhull failure becomes autocage::Error. qhull prints
/// nothing.
Mesh convex_hull(const std::vector<Vec3>& points);

}  // namespace autocage
