// Volume-lowering edge flips. Each round ranks the edges by the volume their flip removes and
// takes them in that order, skipping any whose faces an earlier flip of the round changed. A
// flip is tested like a collapse in decimate.cpp: the two new triangles must keep the clearance
// and meet no other triangle. The region it removes is the tetrahedron (a, b, c, d), bounded by
// the old and the new triangles; no model triangle meets those, so a model triangle is either
// wholly inside the tetrahedron or wholly outside, and testing the model's vertices for being in
// it is enough to keep the whole model inside the cage.
//
// Flips move no vertex, so the tests that read positions alone (the new triangles' angles and
// clearance, the model vertices in the tetrahedron) give a flip the same answer in every round:
// each flip gets them once, and the flips of a round get them in threads, before the round takes
// them in order for the tests that read the faces as they are (fold, crossing). The faces a new
// triangle may cross are found through a box tree of the cage's faces (face_tree.h), kept up to
// date as the round flips them.
#include "core/flip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "core/edge_table.h"
#include "core/face_tree.h"
#include "core/geometry.h"

namespace autocage {

namespace {

struct Flip {
  double gain;
  int a, b, c, d;  // edge (a, b) between faces f1 = (a, b, c) and f2 = (b, a, d)
  int f1, f2;
  // The faces that replace f1 and f2: (a, d, c) and (d, b, c).
  Tri new_f1() const { return {a, d, c}; }
  Tri new_f2() const { return {d, b, c}; }
};

// The third vertex of face t, and whether t runs a -> b.
bool runs(const Tri& t, int a, int b, int* third) {
  for (int k = 0; k < 3; ++k) {
    if (t[k] == a && t[(k + 1) % 3] == b) {
      *third = t[(k + 2) % 3];
      return true;
    }
  }
  return false;
}

}  // namespace

void tighten_by_flips(Mesh& cage, const TriangleBvh& model, double clearance,
                      const FlipOptions& options, FlipStats* stats) {
  FlipStats st;
  const std::vector<Vec3>& V = cage.V;
  const double scale = bounding_box(V).diagonal();
  const double min_gain = 1e-12 * scale * scale * scale;
  const double min_angle = options.min_angle_deg * M_PI / 180.0;
  // The tests of a flip that read positions alone (see the top), by its vertices.
  auto key = [](const Flip& fl) { return std::array<int, 4>{fl.a, fl.b, fl.c, fl.d}; };
  auto placement_holds = [&](const Flip& fl) {
    for (const Tri& t : {fl.new_f1(), fl.new_f2()}) {
      if (triangle_min_angle(V[t[0]], V[t[1]], V[t[2]]) < min_angle ||
          model.triangle_within(V[t[0]], V[t[1]], V[t[2]], clearance)) {
        return false;
      }
    }
    // No model vertex in the tetrahedron the flip cuts away.
    return !model.corner_in_tetrahedron(V[fl.a], V[fl.b], V[fl.c], V[fl.d]);
  };
  std::map<std::array<int, 4>, char> placed;
  for (int round = 0; round < options.rounds; ++round) {
    // The cage's edges as the round begins: a flip turns an edge between two faces that run
    // along it in opposite directions, to one that is not an edge yet.
    const EdgeTable table = edge_table(cage);
    std::vector<Flip> flips;
    for (int e = 0; e < table.size(); ++e) {
      if (table.uses(e) != 2) continue;
      const int u = table.use[table.first[e]], w = table.use[table.first[e] + 1];
      if (EdgeTable::forward(u) == EdgeTable::forward(w)) continue;
      const auto [a, b] = table.edges[e];
      // f1 runs a -> b, f2 b -> a.
      const int f1 = EdgeTable::face(EdgeTable::forward(u) ? u : w);
      const int f2 = EdgeTable::face(EdgeTable::forward(u) ? w : u);
      int c = -1, d = -1;
      runs(cage.F[f1], a, b, &c);
      runs(cage.F[f2], b, a, &d);
      if (c == d || table.find(c, d) >= 0) continue;
      const Vec3& o = V[a];
      const double before =
          tetrahedron_volume(o, V[a], V[b], V[c]) + tetrahedron_volume(o, V[b], V[a], V[d]);
      const double after =
          tetrahedron_volume(o, V[a], V[d], V[c]) + tetrahedron_volume(o, V[d], V[b], V[c]);
      if (before - after > min_gain) flips.push_back({before - after, a, b, c, d, f1, f2});
    }
    std::sort(flips.begin(), flips.end(), [](const Flip& x, const Flip& y) {
      return x.gain != y.gain ? x.gain > y.gain : std::tie(x.a, x.b) < std::tie(y.a, y.b);
    });
    std::vector<const Flip*> untested;
    for (const Flip& fl : flips) {
      if (!placed.count(key(fl))) untested.push_back(&fl);
    }
    std::vector<char> passed(untested.size());
#pragma omp parallel for schedule(dynamic, 4)
    for (long i = 0; i < static_cast<long>(untested.size()); ++i) {
      passed[i] = placement_holds(*untested[i]);
    }
    for (size_t i = 0; i < untested.size(); ++i) placed[key(*untested[i])] = passed[i];
    std::set<std::pair<int, int>> edges;  // undirected, (min, max), kept up to date
    for (const auto& [a, b] : table.edges) edges.insert({a, b});
    std::vector<char> touched(cage.F.size(), 0);
    std::vector<Aabb> boxes;
    boxes.reserve(cage.F.size());
    for (const Tri& t : cage.F) boxes.push_back(triangle_box(V[t[0]], V[t[1]], V[t[2]]));
    FaceTree tree;
    tree.build(boxes);
    int made = 0;
    for (const Flip& fl : flips) {
      if (touched[fl.f1] || touched[fl.f2] || edges.count(std::minmax(fl.c, fl.d))) continue;
      if (!placed.at(key(fl))) continue;
      const Tri n1 = fl.new_f1(), n2 = fl.new_f2();
      // The new pair must not fold onto itself, nor meet the rest of the cage.
      if (mesh_faces_conflict(V, n1, n2)) continue;
      const Aabb box1 = triangle_box(V[n1[0]], V[n1[1]], V[n1[2]]);
      const Aabb box2 = triangle_box(V[n2[0]], V[n2[1]], V[n2[2]]);
      auto meets_rest = [&](const Tri& t, const Aabb& box) {
        return tree.any_of(box, [&](int g) {
          return g != fl.f1 && g != fl.f2 && mesh_faces_conflict(V, t, cage.F[g]);
        });
      };
      if (meets_rest(n1, box1) || meets_rest(n2, box2)) continue;
      cage.F[fl.f1] = n1;
      cage.F[fl.f2] = n2;
      tree.set_box(fl.f1, box1);
      tree.set_box(fl.f2, box2);
      touched[fl.f1] = touched[fl.f2] = 1;
      edges.erase(std::minmax(fl.a, fl.b));
      edges.insert(std::minmax(fl.c, fl.d));
      ++made;
      ++st.flips;
      st.removed_volume += fl.gain;
    }
    if (made == 0) break;
  }
  if (stats) *stats = st;
}

}  // namespace autocage
