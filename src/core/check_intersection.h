// Check 4 of the cage (docs/cage-quality.md): no self-intersection, no degenerate face.
#pragma once

#include "core/bvh.h"
#include "core/check.h"

namespace autocage::cage_check {

/// Fills out's degenerate_faces and intersecting_pairs (each pair once). cage_bvh is over cage.
void measure_self_intersection(const Mesh& cage, const TriangleBvh& cage_bvh, CageCheck& out);

/// A repeated vertex, or a height below 1e-12 of the longest edge.
bool is_degenerate(const Mesh& mesh, const Tri& t);

/// Do faces f and g of the mesh (neither degenerate) meet beyond the vertices they share?
bool faces_intersect(const Mesh& mesh, int f, int g);

}  // namespace autocage::cage_check
