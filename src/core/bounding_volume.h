// Stage 1 of Kanaya et al.: the bounding volume of the model, an AABB or a PCA-oriented OBB.
#pragma once

#include <array>
#include <vector>

#include "core/mesh.h"

namespace autocage {

enum class BvType { Aabb, Obb };

/// A box: the points center + sum_i t_i * axes.col(i) with |t_i| <= half(i).
/// axes is a rotation (orthonormal, right-handed); identity for an AABB.
struct Box {
  Vec3 center = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
  Vec3 half = Vec3::Zero();

  /// The 8 corners; bit k of the index picks the sign along axis k.
  std::array<Vec3, 8> corners() const;
  bool contains(const Vec3& p, double eps = 0) const;
  double volume() const { return 8.0 * half.prod(); }
  /// The same box grown by `margin` on every side.
  Box inflated(double margin) const;
};

struct BvOptions {
  BvType type = BvType::Aabb;  // the paper shows both; AABB is its example
};

/// Fits a box to points[subset] (all points when subset is empty). For OBB the axes are the
/// principal axes of the points' covariance, sorted by decreasing variance, right-handed, and the
/// extents come from the projections. Degenerate sets (one point, collinear, coplanar) give a
/// box with zero extent along the missing directions.
Box fit_box(const std::vector<Vec3>& points, const std::vector<int>& subset, BvType type);

/// The smallest even face count box_mesh() makes.
constexpr int kBoxFaces = 12;

/// The box's surface as a closed, outward mesh of `faces` triangles (even, at least kBoxFaces;
/// the box not flat): a lattice of cells as near to squares as the count allows, two triangles a
/// cell, then the longest edges split at their midpoints (two faces more each) until there are
/// `faces`. The surface stays the box's, and its triangles are as thin as its sides make them,
/// no thinner (a long box's sides are strips one cell high).
Mesh box_mesh(const Box& box, int faces);

/// A closed, outward mesh of `faces` triangles (4, 6, 8 or 10) with the box strictly inside: a
/// tetrahedron, or a bipyramid on a triangle, a square or a pentagon, made about the box's cube
/// and stretched with it. For budgets below kBoxFaces.
Mesh enclosing_polyhedron(const Box& box, int faces);

}  // namespace autocage
