// The edges of a triangle mesh, each with the face sides that use it: what every test of
// closedness, manifoldness and orientation, and every walk across edges, reads.
//
// Side k of face f (numbered 3 f + k) runs from F[f][k] to F[f][(k + 1) % 3]. A side from a vertex
// to itself (a face with a repeated vertex) belongs to no edge.
#pragma once

#include <array>
#include <vector>

#include "core/mesh.h"

namespace autocage {

/// E undirected edges and the uses of each by a face side, in compressed rows.
struct EdgeTable {
  std::vector<std::array<int, 2>> edges;  // #E edges {a, b}, a < b, sorted
  std::vector<int> first;                 // #E + 1: edge e's uses are use[first[e], first[e + 1])
  // By edge, then by side (so by face): 2 side + 1 if the side runs from edges[e][0] to [1].
  std::vector<int> use;

  int size() const { return static_cast<int>(edges.size()); }
  int uses(int e) const { return first[e + 1] - first[e]; }
  /// Edge {a, b} (either order), or -1: a binary search.
  int find(int a, int b) const;

  static int side(int u) { return u >> 1; }
  static int face(int u) { return (u >> 1) / 3; }
  static bool forward(int u) { return u & 1; }
};

/// The edge table of faces F over vertices 0 .. vertex_count-1 (every index in range). Linear in
/// practice: sides are bucketed by their lower vertex, then each small bucket sorted.
EdgeTable edge_table(const std::vector<Tri>& F, int vertex_count);
EdgeTable edge_table(const Mesh& mesh);

/// For each side 3 f + k of the table's faces (`faces` of them), its edge; -1 for a side from a
/// vertex to itself.
std::vector<int> side_edges(const EdgeTable& table, int faces);

/// What the uses of the edges say about the surface.
struct EdgeCounts {
  int boundary = 0;     // edges used once
  int nonmanifold = 0;  // edges used three or more times
  int misoriented = 0;  // edges whose uses in the two directions do not balance
  bool paired = true;   // every edge used an even number of times (ray parity is well defined)

  /// No boundary edge and every edge used an even number of times: inside and outside are
  /// defined (a non-manifold surface may be closed in this sense).
  bool closed() const { return boundary == 0 && paired; }
};
/// The counts without building the table (half its memory; the same bucketing).
EdgeCounts count_edges(const Mesh& mesh);

}  // namespace autocage
