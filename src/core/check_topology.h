// Checks 1-3 of the cage (docs/cage-quality.md): closed, 2-manifold, outward oriented.
#pragma once

#include "core/check.h"

namespace autocage::cage_check {

/// Fills out's boundary_edges, nonmanifold_edges, nonmanifold_vertices, misoriented_edges and
/// cage_volume. Returns whether the cage's edges pair up (EdgeCounts::closed): only then are
/// inside and outside defined, for the orientation's sign and checks 6 and 7.
bool measure_topology(const Mesh& cage, CageCheck& out);

/// Vertices whose faces, joined when they share an edge at the vertex, form more than one fan.
int count_bowtie_vertices(const Mesh& mesh);

}  // namespace autocage::cage_check
