// The live triangle mesh an edge-collapse decimation works on (decimate.h, decimate_to_model.h):
// faces keep their index while the mesh is collapsed, dead ones flagged, with each vertex's live
// faces and a box tree over the faces for crossing tests. Collapsing edge (u, v) replaces the star
// (the faces around u or v) by the fan: every face of the star but the two on the edge, with v
// renamed u. What a collapse is allowed, and where u goes, is the decimator's to decide.
#pragma once

#include <utility>
#include <vector>

#include "core/cage_halves.h"
#include "core/face_tree.h"
#include "core/mesh.h"
#include "core/stamp_marks.h"

namespace autocage {

/// A face of a fan: the index of the star's face it replaces, and its corners.
using FanFace = std::pair<int, Tri>;

class CollapseMesh {
 public:
  CollapseMesh() = default;
  /// `mesh` closed and manifold, every face alive. The tree is built by rebuild_tree(), and must
  /// be built again in a copy (it refers to the faces' flags of the mesh it was built on).
  explicit CollapseMesh(const Mesh& mesh);
  /// The mesh that `a` and `b`, both started from `cage` and each changing only faces whose
  /// vertices all lie inside its own region (b's is `b_region`, apart from a's), leave together:
  /// each face as the side that changed it left it, each vertex as the side whose region held it.
  /// The tree is built by rebuild_tree().
  CollapseMesh(const Mesh& cage, const CollapseMesh& a, const CollapseMesh& b,
               const Region& b_region);
  /// That mesh's live faces over the vertices they use, without the bookkeeping (a snapshot of
  /// two halves at work).
  static Mesh joined(const Mesh& cage, const CollapseMesh& a, const CollapseMesh& b,
                     const Region& b_region);

  std::vector<Vec3> V;
  std::vector<Tri> F;
  std::vector<char> alive;           // by face
  std::vector<char> vertex_alive;    // v of every collapse dies
  std::vector<std::vector<int>> vf;  // live faces around each vertex
  int face_count = 0;                // live faces
  FaceTree tree;                     // boxes of the live faces, as they were last set
  int tree_faces = 0;                // live faces when the tree was built

  static bool has(const Tri& t, int x) { return t[0] == x || t[1] == x || t[2] == x; }

  /// The faces around u or v, once each (u's first), into `around`, and the two on edge (u, v)
  /// into `shared`; false if the edge is not on exactly two faces.
  bool gather(int u, int v, std::vector<int>& around, int (&shared)[2]) const;
  /// The link condition: u and v have exactly the two opposite vertices as common neighbours (and
  /// the mesh is more than a tetrahedron), so the collapse keeps the mesh manifold.
  bool link_holds(int u, int v);
  /// The fan of collapsing (u, v) over the star `around` gathered with `shared`, in the star's
  /// order; the star's faces are marked (in_star).
  void build_fan(int u, int v, const std::vector<int>& around, const int (&shared)[2],
                 std::vector<FanFace>& fan);
  /// Marks `faces` as the star (in_star), for a star that stays whole (a vertex moving).
  void mark_star(const std::vector<int>& faces);
  /// Face f is of the star last built or marked: its tree box is the old face's.
  bool in_star(int f) const { return star_marks_.test(f); }

  /// Makes the collapse of (u, v) whose fan is `fan` (u already at its new place): the faces in
  /// `shared` die, the fan's take their place and boxes, v's faces go to u and v dies. The tree
  /// must have been built since the mesh was made or copied.
  void apply(int u, int v, const int (&shared)[2], const std::vector<FanFace>& fan);
  /// The vertices of u's faces but u, once each, in the order of u's faces, into `out`.
  void ring(int u, std::vector<int>& out);
  /// visit(a, b) for each live edge once, a < b, in the order of the faces: each edge of the
  /// closed, oriented cage runs once each way, and is taken where it runs upward.
  template <class Visit>
  void for_each_edge(Visit&& visit) const {
    for (size_t f = 0; f < F.size(); ++f) {
      if (!alive[f]) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = F[f][k], b = F[f][(k + 1) % 3];
        if (a < b) visit(a, b);
      }
    }
  }

  /// The tree's box of face f, set again from where its corners are now.
  void update_box(int f) { tree.set_box(f, triangle_box(V[F[f][0]], V[F[f][1]], V[F[f][2]])); }
  /// The tree over the live faces as they are.
  void rebuild_tree();
  /// The live faces over the vertices they use (live_mesh).
  Mesh compact() const;

 private:
  // Into V, vertex_alive, F and alive (a's to begin with): each vertex from the side whose region
  // holds it, each face from the side that changed it (the joining constructor's rule).
  static void take_sides(const Mesh& cage, const CollapseMesh& a, const CollapseMesh& b,
                         const Region& b_region, std::vector<Vec3>& V,
                         std::vector<char>& vertex_alive, std::vector<Tri>& F,
                         std::vector<char>& alive);

  Marks link_marks_, seen_marks_, star_marks_;
};

}  // namespace autocage
