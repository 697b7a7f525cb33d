#include "core/collapse_mesh.h"

#include <algorithm>

namespace autocage {

CollapseMesh::CollapseMesh(const Mesh& mesh)
    : V(mesh.V),
      F(mesh.F),
      alive(mesh.F.size(), 1),
      vertex_alive(mesh.V.size(), 1),
      vf(vertex_faces(mesh)),
      face_count(static_cast<int>(mesh.F.size())),
      link_marks_(mesh.V.size()),
      seen_marks_(mesh.V.size()),
      star_marks_(mesh.F.size()) {}

CollapseMesh::CollapseMesh(const Mesh& cage, const CollapseMesh& a, const CollapseMesh& b,
                           const Region& b_region)
    : CollapseMesh(a) {
  take_sides(cage, a, b, b_region, V, vertex_alive, F, alive);
  face_count = static_cast<int>(std::count(alive.begin(), alive.end(), 1));
  for (auto& list : vf) list.clear();
  for (size_t f = 0; f < F.size(); ++f) {
    if (!alive[f]) continue;
    for (int x : F[f]) vf[x].push_back(static_cast<int>(f));
  }
  tree = FaceTree();
  tree_faces = 0;
}

Mesh CollapseMesh::joined(const Mesh& cage, const CollapseMesh& a, const CollapseMesh& b,
                          const Region& b_region) {
  std::vector<Vec3> V = a.V;
  std::vector<char> vertex_alive = a.vertex_alive;
  std::vector<Tri> F = a.F;
  std::vector<char> alive = a.alive;
  take_sides(cage, a, b, b_region, V, vertex_alive, F, alive);
  return live_mesh(V, F, alive);
}

void CollapseMesh::take_sides(const Mesh& cage, const CollapseMesh& a, const CollapseMesh& b,
                              const Region& b_region, std::vector<Vec3>& V,
                              std::vector<char>& vertex_alive, std::vector<Tri>& F,
                              std::vector<char>& alive) {
  for (size_t x = 0; x < V.size(); ++x) {
    if (!b_region.holds(cage.V[x])) continue;
    V[x] = b.V[x];
    vertex_alive[x] = b.vertex_alive[x];
  }
  for (size_t f = 0; f < F.size(); ++f) {
    const bool by_a = !a.alive[f] || a.F[f] != cage.F[f];
    const CollapseMesh& side = by_a ? a : b;
    alive[f] = side.alive[f];
    F[f] = side.F[f];
  }
}

bool CollapseMesh::gather(int u, int v, std::vector<int>& around, int (&shared)[2]) const {
  around.clear();
  int n_shared = 0;
  for (int f : vf[u]) {
    around.push_back(f);
    if (has(F[f], v)) {
      if (n_shared == 2) return false;
      shared[n_shared++] = f;
    }
  }
  if (n_shared != 2) return false;
  for (int f : vf[v]) {
    if (!has(F[f], u)) around.push_back(f);
  }
  return true;
}

bool CollapseMesh::link_holds(int u, int v) {
  link_marks_.clear();
  for (int f : vf[u]) {
    for (int x : F[f]) link_marks_.set(x);
  }
  seen_marks_.clear();
  int common = 0;
  for (int f : vf[v]) {
    for (int x : F[f]) {
      if (x != u && x != v && link_marks_.test(x) && !seen_marks_.test_and_set(x)) ++common;
    }
  }
  return common == 2 && face_count > 4;
}

void CollapseMesh::build_fan(int u, int v, const std::vector<int>& around, const int (&shared)[2],
                             std::vector<FanFace>& fan) {
  fan.clear();
  star_marks_.clear();
  star_marks_.set(shared[0]);
  star_marks_.set(shared[1]);
  for (int f : around) {
    if (f == shared[0] || f == shared[1]) continue;
    Tri t = F[f];
    for (int& x : t) {
      if (x == v) x = u;
    }
    fan.push_back({f, t});
    star_marks_.set(f);
  }
}

void CollapseMesh::mark_star(const std::vector<int>& faces) {
  star_marks_.clear();
  for (int f : faces) star_marks_.set(f);
}

void CollapseMesh::apply(int u, int v, const int (&shared)[2], const std::vector<FanFace>& fan) {
  for (int s : shared) {
    alive[s] = 0;
    for (int x : F[s]) {
      auto& list = vf[x];
      list.erase(std::find(list.begin(), list.end(), s));
    }
  }
  face_count -= 2;
  for (const auto& [f, t] : fan) {
    F[f] = t;
    update_box(f);
  }
  // The faces left around v all become u's (none of them had u: those were the shared two).
  vf[u].insert(vf[u].end(), vf[v].begin(), vf[v].end());
  vf[v].clear();
  vertex_alive[v] = 0;
}

void CollapseMesh::ring(int u, std::vector<int>& out) {
  out.clear();
  seen_marks_.clear();
  seen_marks_.set(u);
  for (int f : vf[u]) {
    for (int x : F[f]) {
      if (!seen_marks_.test_and_set(x)) out.push_back(x);
    }
  }
}

void CollapseMesh::rebuild_tree() {
  std::vector<Aabb> boxes(F.size());
  for (size_t f = 0; f < F.size(); ++f) {
    if (alive[f]) boxes[f] = triangle_box(V[F[f][0]], V[F[f][1]], V[F[f][2]]);
  }
  tree.build(boxes, alive);
  tree_faces = face_count;
}

Mesh CollapseMesh::compact() const { return live_mesh(V, F, alive); }

}  // namespace autocage
