#include "render/vertex_data.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace autocage::render {

namespace {

glm::vec3 to_glm(const Vec3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

// The same corners and order as Box::corners() (bit k of the index picks the sign along axis k),
// computed here so the renderer does not depend on the bounding-volume stage's code.
std::array<Vec3, 8> box_corners(const Box& box) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    Vec3 p = box.center;
    for (int k = 0; k < 3; ++k) p += ((i >> k) & 1 ? 1.0 : -1.0) * box.half[k] * box.axes.col(k);
    c[i] = p;
  }
  return c;
}

// Darkens the faces from `first` on of every other box (by `index`), so that neighbours show.
void alternate_shade(SurfaceData* surface, size_t first, size_t index) {
  if (!surface || index % 2 == 0) return;
  for (size_t k = first; k < surface->vertices.size(); ++k) surface->vertices[k].color *= 0.7f;
}

}  // namespace

SurfaceData smooth_surface(const Mesh& mesh, const glm::vec3& color) {
  // The unnormalised cross product of a face's edges is its normal scaled by twice its area, so
  // summing them weights each face by its area.
  std::vector<Vec3> sums(mesh.V.size(), Vec3::Zero());
  for (const Tri& t : mesh.F) {
    const Vec3 n = (mesh.V[t[1]] - mesh.V[t[0]]).cross(mesh.V[t[2]] - mesh.V[t[0]]);
    for (int k : t) sums[k] += n;
  }
  SurfaceData data;
  data.vertices.reserve(mesh.V.size());
  for (size_t i = 0; i < mesh.V.size(); ++i) {
    const double len = sums[i].norm();
    const Vec3 n = len > 0 ? Vec3(sums[i] / len) : Vec3(0, 1, 0);  // isolated or degenerate
    data.vertices.push_back({to_glm(mesh.V[i]), to_glm(n), color});
  }
  data.indices.reserve(mesh.F.size() * 3);
  for (const Tri& t : mesh.F) {
    for (int k : t) data.indices.push_back(static_cast<uint32_t>(k));
  }
  return data;
}

SurfaceData faceted_surface(const Mesh& mesh, const glm::vec3& color) {
  SurfaceData data;
  data.vertices.reserve(mesh.F.size() * 3);
  for (int f = 0; f < static_cast<int>(mesh.F.size()); ++f) {
    const glm::vec3 n = to_glm(face_normal(mesh, f));
    for (int k : mesh.F[f]) data.vertices.push_back({to_glm(mesh.V[k]), n, color});
  }
  return data;
}

SurfaceData faceted_surface(const Mesh& mesh, const std::vector<glm::vec3>& colors) {
  SurfaceData data;
  data.vertices.reserve(mesh.F.size() * 3);
  for (int f = 0; f < static_cast<int>(mesh.F.size()); ++f) {
    const glm::vec3 n = to_glm(face_normal(mesh, f));
    for (int k : mesh.F[f]) data.vertices.push_back({to_glm(mesh.V[k]), n, colors.at(k)});
  }
  return data;
}

LineData mesh_edges(const Mesh& mesh, const glm::vec3& color) {
  LineData data;
  data.vertices.reserve(mesh.V.size());
  for (const Vec3& p : mesh.V) data.vertices.push_back({to_glm(p), color});
  const auto edges = unique_edges(mesh);
  data.indices.reserve(edges.size() * 2);
  for (const auto& e : edges) {
    data.indices.push_back(static_cast<uint32_t>(e[0]));
    data.indices.push_back(static_cast<uint32_t>(e[1]));
  }
  return data;
}

void append_box(const Box& box, const glm::vec3& color, SurfaceData* surface, LineData* lines) {
  const std::array<Vec3, 8> c = box_corners(box);
  if (surface) {
    // Each face: the axis it is normal to and its side; corners listed counter-clockwise from
    // outside for the + side (a right-handed frame), reversed for the - side.
    for (int axis = 0; axis < 3; ++axis) {
      const int u = 1 << ((axis + 1) % 3), v = 1 << ((axis + 2) % 3);
      for (int side = 0; side < 2; ++side) {
        const int base = side ? 1 << axis : 0;
        std::array<int, 4> q = {base, base | u, base | u | v, base | v};
        if (!side) std::swap(q[1], q[3]);
        const glm::vec3 n = to_glm((side ? 1.0 : -1.0) * box.axes.col(axis));
        for (int k : {0, 1, 2, 0, 2, 3}) surface->vertices.push_back({to_glm(c[q[k]]), n, color});
      }
    }
  }
  if (lines) {
    for (int i = 0; i < 8; ++i) {
      for (int axis = 0; axis < 3; ++axis) {
        const int j = i | (1 << axis);
        if (j == i) continue;  // each edge once, from its corner with the bit clear
        lines->vertices.push_back({to_glm(c[i]), color});
        lines->vertices.push_back({to_glm(c[j]), color});
      }
    }
  }
}

glm::vec3 depth_color(int depth) {
  static const glm::vec3 kPalette[] = {
      {0.95f, 0.75f, 0.20f},  // 0: gold, as the bounding volume
      {0.96f, 0.50f, 0.22f},  // orange
      {0.62f, 0.86f, 0.28f},  // lime
      {0.22f, 0.80f, 0.72f},  // teal
      {0.86f, 0.36f, 0.80f},  // magenta (the paper's y,y,x,x leaves)
      {0.55f, 0.45f, 0.95f},  // violet
      {0.30f, 0.62f, 0.96f},  // blue
      {0.95f, 0.35f, 0.40f},  // red
  };
  constexpr int n = sizeof(kPalette) / sizeof(kPalette[0]);
  return kPalette[((depth % n) + n) % n];
}

void append_cube(const Vec3& lo, double size, const glm::vec3& color, SurfaceData* surface,
                 LineData* lines) {
  Box box;
  box.center = lo + Vec3::Constant(0.5 * size);
  box.axes = Mat3::Identity();
  box.half = Vec3::Constant(0.5 * size);
  append_box(box, color, surface, lines);
}

glm::vec3 scale_color(double t) {
  if (std::isnan(t)) return glm::vec3(0.5f);
  // Samples of viridis at 0, 1/4, 1/2, 3/4, 1, interpolated linearly.
  static const glm::vec3 kStops[] = {{0.267f, 0.005f, 0.329f},
                                     {0.229f, 0.322f, 0.546f},
                                     {0.128f, 0.567f, 0.551f},
                                     {0.369f, 0.789f, 0.383f},
                                     {0.993f, 0.906f, 0.144f}};
  const double x = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(x));
  return glm::mix(kStops[i], kStops[i + 1], static_cast<float>(x - i));
}

void append_tree_depth(const BvTree& tree, int depth, SurfaceData* surface, LineData* lines) {
  size_t index = 0;
  for (const BvNode& node : tree.nodes) {
    if (node.depth != depth && !(node.children.empty() && node.depth < depth)) continue;
    const size_t first = surface ? surface->vertices.size() : 0;
    append_box(node.box, depth_color(node.depth), surface, lines);
    alternate_shade(surface, first, index++);
  }
}

void append_tree_leaves(const BvTree& tree, SurfaceData* surface, LineData* lines) {
  for (size_t i = 0; i < tree.leaves.size(); ++i) {
    const BvNode& node = tree.nodes.at(tree.leaves[i]);
    const glm::vec3 color = depth_color(node.depth);
    const size_t first = surface ? surface->vertices.size() : 0;
    append_box(node.box, color, surface, lines);
    alternate_shade(surface, first, i);
  }
}

}  // namespace autocage::render
