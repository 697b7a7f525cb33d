// Stage 2 of Kanaya et al.: the bounding-volume tree. A node's vertices are split by a plane
// through their centroid; the plane's normal comes from the split plan. Each child's box is
// refitted to its vertices and empty children are dropped. A vertex exactly on a plane goes to the
// negative side; a node with fewer than two vertices is not split (it is a leaf above the plan's
// depth). Children are ordered by side code (bit k set: positive side of plane k).
#pragma once

#include <string>
#include <vector>

#include "core/bounding_volume.h"

namespace autocage {

/// How nodes are split.
/// - Axes: one axis per level ("y,y,x,x" is the paper's example: 16 leaves). For OBB, x, y, z are
///   the node's own principal axes (x the longest).
/// - Octree: 8-way split by the three planes through the centroid, `depth` levels.
/// - Longest: split across the node's longest box axis, `depth` levels.
struct SplitPlan {
  enum class Kind { Axes, Octree, Longest };
  Kind kind = Kind::Axes;
  std::vector<int> axes = {1, 1, 0, 0};  // Kind::Axes: 0=x, 1=y, 2=z per level
  int depth = 4;                         // Kind::Octree and Kind::Longest

  /// "y,y,x,x" (1 to 12 of x, y, z; spaces around commas allowed), "octree:D", "longest:D" with D
  /// in 1..8. Raises OptionError saying what is allowed.
  static SplitPlan parse(const std::string& text);
  std::string str() const;
  int levels() const { return kind == Kind::Axes ? static_cast<int>(axes.size()) : depth; }
};

struct BvTreeOptions {
  SplitPlan split;  // the paper's y,y,x,x
};

struct BvNode {
  Box box;
  int depth = 0;
  int parent = -1;
  std::vector<int> children;  // indices into BvTree::nodes; empty for a leaf
  std::vector<int> vertices;  // indices of the model vertices inside this node (every node, not
                              // only leaves; a parent's list is the union of its children's)
};

struct BvTree {
  std::vector<BvNode> nodes;  // nodes[0] is the root, whose box is the stage-1 bounding volume
  std::vector<int> leaves;    // indices into nodes, in depth-first order
};

BvTree build_bv_tree(const std::vector<Vec3>& points, const BvOptions& bv,
                     const BvTreeOptions& options);

}  // namespace autocage
