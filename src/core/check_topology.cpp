// Checks 1-3 (docs/cage-quality.md): closed, 2-manifold, outward oriented. The cage's edge counts
// come from its sorted edge uses (edge_table.h): an edge used once is a boundary edge, more than
// twice non-manifold; uses in the two directions that do not balance disagree in orientation. A
// vertex is a bow-tie when its faces, joined through the edges at the vertex, fall into more than
// one fan. An outward surface has a positive signed volume (the divergence theorem), which means
// something only when every edge pairs up.
#include "core/check_topology.h"

#include <algorithm>
#include <cassert>
#include <utility>
#include <vector>

#include "core/edge_table.h"
#include "core/union_find.h"

namespace autocage::cage_check {

bool measure_topology(const Mesh& cage, CageCheck& out) {
  const EdgeCounts edges = count_edges(cage);
  out.boundary_edges = edges.boundary;
  out.nonmanifold_edges = edges.nonmanifold;
  out.nonmanifold_vertices = count_bowtie_vertices(cage);
  out.misoriented_edges = edges.misoriented;
  out.cage_volume = signed_volume(cage);
  return edges.closed();
}

int count_bowtie_vertices(const Mesh& mesh) {
  std::vector<std::vector<int>> faces_at = vertex_faces(mesh);
  int bowties = 0;
  std::vector<std::pair<int, int>> spokes;  // (other vertex, local face index)
  UnionFind fans;
  for (int v = 0; v < static_cast<int>(faces_at.size()); ++v) {
    std::vector<int>& faces = faces_at[v];
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    if (faces.size() < 2) continue;
    spokes.clear();
    for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
      for (int w : mesh.F[faces[i]]) {
        if (w != v) spokes.push_back({w, i});
      }
    }
    std::sort(spokes.begin(), spokes.end());
    fans.reset(static_cast<int>(faces.size()));
    for (size_t k = 1; k < spokes.size(); ++k) {
      if (spokes[k].first == spokes[k - 1].first)
        fans.unite(spokes[k].second, spokes[k - 1].second);
    }
    int roots = 0;
    for (int i = 0; i < fans.size(); ++i) roots += fans.is_root(i);
    assert(roots >= 1);
    if (roots > 1) ++bowties;
  }
  return bowties;
}

}  // namespace autocage::cage_check
