#include "core/mesh.h"

#include <algorithm>
#include <cmath>

#include "core/edge_table.h"

namespace autocage {

Aabb bounding_box(const std::vector<Vec3>& points) {
  Aabb box;
  for (const Vec3& p : points) box.extend(p);
  return box;
}

Vec3 face_normal(const Mesh& mesh, int f) {
  const Tri& t = mesh.F[f];
  Vec3 n = (mesh.V[t[1]] - mesh.V[t[0]]).cross(mesh.V[t[2]] - mesh.V[t[0]]);
  double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double face_area(const Mesh& mesh, int f) {
  const Tri& t = mesh.F[f];
  return 0.5 * (mesh.V[t[1]] - mesh.V[t[0]]).cross(mesh.V[t[2]] - mesh.V[t[0]]).norm();
}

Aabb face_box(const Mesh& mesh, int f) {
  Aabb box;
  for (int v : mesh.F[f]) box.extend(mesh.V[v]);
  return box;
}

double surface_area(const Mesh& mesh) {
  double a = 0;
  for (int f = 0; f < static_cast<int>(mesh.F.size()); ++f) a += face_area(mesh, f);
  return a;
}

Mesh live_mesh(const std::vector<Vec3>& V, const std::vector<Tri>& F,
               const std::vector<char>& alive) {
  Mesh out;
  std::vector<int> index(V.size(), -1);
  for (size_t f = 0; f < F.size(); ++f) {
    if (!alive[f]) continue;
    Tri t;
    for (int k = 0; k < 3; ++k) {
      int& i = index[F[f][k]];
      if (i < 0) {
        i = static_cast<int>(out.V.size());
        out.V.push_back(V[F[f][k]]);
      }
      t[k] = i;
    }
    out.F.push_back(t);
  }
  return out;
}

double signed_volume(const Mesh& mesh) {
  // Relative to the first vertex: keeps the sum well conditioned far from the origin.
  if (mesh.V.empty()) return 0;
  const Vec3 o = mesh.V[0];
  double v = 0;
  const size_t n = mesh.F.size();
  for (size_t f = 0; f < n; ++f) {
    prefetch_corners_ahead(mesh, f);
    const Tri& t = mesh.F[f];
    v += (mesh.V[t[0]] - o).dot((mesh.V[t[1]] - o).cross(mesh.V[t[2]] - o));
  }
  return v / 6.0;
}

std::vector<std::array<int, 2>> unique_edges(const Mesh& mesh) { return edge_table(mesh).edges; }

std::vector<std::vector<int>> vertex_neighbours(const Mesh& mesh) {
  std::vector<std::vector<int>> nb(mesh.V.size());
  for (const auto& e : unique_edges(mesh)) {
    nb[e[0]].push_back(e[1]);
    nb[e[1]].push_back(e[0]);
  }
  for (auto& n : nb) std::sort(n.begin(), n.end());
  return nb;
}

std::vector<std::vector<int>> vertex_faces(const Mesh& mesh) {
  std::vector<std::vector<int>> vf(mesh.V.size());
  for (int f = 0; f < static_cast<int>(mesh.F.size()); ++f) {
    for (int v : mesh.F[f]) vf[v].push_back(f);
  }
  return vf;
}

Mesh subdivide_midpoint(const Mesh& mesh) {
  Mesh out;
  out.V = mesh.V;
  const int nf = static_cast<int>(mesh.F.size());
  const EdgeTable edges = edge_table(mesh);
  const std::vector<int> side_edge = side_edges(edges, nf);
  std::vector<int> midpoint(edges.size(), -1);  // numbered as the faces first reach them
  auto mid = [&](int f, int k) {
    const int e = side_edge[3 * f + k];
    if (e < 0) return mesh.F[f][k];  // a side from a vertex to itself: its midpoint is the vertex
    int& id = midpoint[e];
    if (id < 0) {
      id = static_cast<int>(out.V.size());
      out.V.push_back(0.5 * (mesh.V[edges.edges[e][0]] + mesh.V[edges.edges[e][1]]));
    }
    return id;
  };
  out.F.reserve(mesh.F.size() * 4);
  for (int f = 0; f < nf; ++f) {
    const Tri& t = mesh.F[f];
    int ab = mid(f, 0), bc = mid(f, 1), ca = mid(f, 2);
    out.F.push_back({t[0], ab, ca});
    out.F.push_back({ab, t[1], bc});
    out.F.push_back({ca, bc, t[2]});
    out.F.push_back({ab, bc, ca});
  }
  return out;
}

Mesh make_icosphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  m.V = {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0),
         Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t), Vec3(0, 1, -t),
         Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  m.F = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
         {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
         {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& v : m.V) v.normalize();
  for (int i = 0; i < levels; ++i) {
    m = subdivide_midpoint(m);
    for (Vec3& v : m.V) v.normalize();
  }
  return m;
}

}  // namespace autocage
