// The vertex arrays the renderer uploads, built on the CPU (no GL here, so tests can check them):
// lit surfaces with smooth or per-face normals, and coloured line sets for wireframes and boxes.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "core/bounding_volume.h"
#include "core/bv_tree.h"
#include "core/mesh.h"

namespace autocage::render {

struct SurfaceVertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 color;
};

/// Triangles: indexed when `indices` is non-empty, else every three vertices make one.
struct SurfaceData {
  std::vector<SurfaceVertex> vertices;
  std::vector<uint32_t> indices;
};

struct LineVertex {
  glm::vec3 position;
  glm::vec3 color;
};

/// Segments: index pairs when `indices` is non-empty, else every two vertices make one.
/// The vertices alone are also the layer's points.
struct LineData {
  std::vector<LineVertex> vertices;
  std::vector<uint32_t> indices;
};

/// Shared vertices with area-weighted vertex normals (the dense model: smooth shading).
SurfaceData smooth_surface(const Mesh& mesh, const glm::vec3& color = glm::vec3(1.0f));
/// Three vertices per face, each with the face's normal (cage, hull, net: facets read clearly).
SurfaceData faceted_surface(const Mesh& mesh, const glm::vec3& color = glm::vec3(1.0f));
/// The same with a colour per mesh vertex (#V colours).
SurfaceData faceted_surface(const Mesh& mesh, const std::vector<glm::vec3>& colors);
/// The mesh's vertices and its unique edges.
LineData mesh_edges(const Mesh& mesh, const glm::vec3& color = glm::vec3(1.0f));

/// Appends the box's six faces (outward normals) to `surface` and its twelve edges to `lines`.
void append_box(const Box& box, const glm::vec3& color, SurfaceData* surface, LineData* lines);

/// The colour of a BV-tree node at `depth`: a fixed palette, so a depth always looks the same.
glm::vec3 depth_color(int depth);

/// The nodes of the tree at `depth` (the leaves above it too, where the tree stops short), each
/// in its depth's colour, faces alternating in brightness as append_tree_leaves' do.
void append_tree_depth(const BvTree& tree, int depth, SurfaceData* surface, LineData* lines);

/// The axis-aligned cube [lo, lo + size]^3, as append_box.
void append_cube(const Vec3& lo, double size, const glm::vec3& color, SurfaceData* surface,
                 LineData* lines);

/// A colour scale for values in [0, 1] (clamped): dark blue through teal and green to yellow, a
/// perceptually ordered ramp that reads in grey too. NaN: grey.
glm::vec3 scale_color(double t);

/// Every leaf of the tree as a box in its depth's colour. Neighbouring leaves usually share a
/// depth, so faces alternate in brightness with the leaf's index to keep them apart.
void append_tree_leaves(const BvTree& tree, SurfaceData* surface, LineData* lines);

}  // namespace autocage::render
