// The triangle mesh shared by every stage, and a few measures on it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <vector>

namespace autocage {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Tri = std::array<int, 3>;

/// A triangle mesh. V: #V positions; F: #F triangles, counter-clockwise seen from outside.
struct Mesh {
  std::vector<Vec3> V;
  std::vector<Tri> F;

  bool empty() const { return V.empty() || F.empty(); }
};

/// Axis-aligned box; empty() until a point is added.
struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return min.x() > max.x(); }
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  Vec3 center() const { return 0.5 * (min + max); }
  Vec3 extent() const { return max - min; }
  double diagonal() const { return empty() ? 0.0 : extent().norm(); }
  bool contains(const Vec3& p, double eps = 0) const {
    return (p.array() >= min.array() - eps).all() && (p.array() <= max.array() + eps).all();
  }
};

/// Do the closed boxes a and b share a point?
inline bool overlap(const Aabb& a, const Aabb& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

/// A pass over a large mesh's triangles in order reads their corners wherever the indices put
/// them, mostly cache misses; asking for the corners of the triangle this many ahead
/// (prefetch_corners) overlaps them.
constexpr int kPrefetchAhead = 16;
inline void prefetch_corners(const Mesh& mesh, const Tri& t) {
  for (int v : t) __builtin_prefetch(mesh.V.data() + v);
}
/// In a pass over the faces in order, at face f: the corners of the face kPrefetchAhead on.
inline void prefetch_corners_ahead(const Mesh& mesh, size_t f) {
  if (f + kPrefetchAhead < mesh.F.size()) prefetch_corners(mesh, mesh.F[f + kPrefetchAhead]);
}

/// The box of triangle (a, b, c).
inline Aabb triangle_box(const Vec3& a, const Vec3& b, const Vec3& c) {
  Aabb box;
  box.min = a.cwiseMin(b).cwiseMin(c);
  box.max = a.cwiseMax(b).cwiseMax(c);
  return box;
}

Aabb bounding_box(const std::vector<Vec3>& points);

/// Unit normal of face f (zero for a degenerate face).
Vec3 face_normal(const Mesh& mesh, int f);
double face_area(const Mesh& mesh, int f);
/// The bounding box of face f.
Aabb face_box(const Mesh& mesh, int f);
double surface_area(const Mesh& mesh);

/// The faces F[f] with alive[f] set, in order, over the vertices of V they use, renumbered in the
/// order the faces first use them: what is left of a mesh being edited.
Mesh live_mesh(const std::vector<Vec3>& V, const std::vector<Tri>& F,
               const std::vector<char>& alive);

/// Signed volume by the divergence theorem: positive for a closed, outward-oriented mesh.
double signed_volume(const Mesh& mesh);

/// The mesh's undirected edges (a < b), each once, sorted: edge_table(mesh).edges (a side from a
/// vertex to itself is no edge).
std::vector<std::array<int, 2>> unique_edges(const Mesh& mesh);

/// For each vertex, its neighbours through edges (sorted, unique).
std::vector<std::vector<int>> vertex_neighbours(const Mesh& mesh);

/// For each vertex, the faces that use it.
std::vector<std::vector<int>> vertex_faces(const Mesh& mesh);

/// 1:4 midpoint subdivision: each triangle into four, new vertices shared along edges.
Mesh subdivide_midpoint(const Mesh& mesh);

/// The unit sphere as an icosahedron subdivided `levels` times, every vertex pushed onto the
/// sphere after each level (level 2: 162 vertices, 320 faces). Outward, closed, 2-manifold.
Mesh make_icosphere(int levels);

}  // namespace autocage
