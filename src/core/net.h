// Stage 4 of Kanaya et al.: the triangular net. The hull is split 1:4 at edge midpoints, then the
// long thin triangles a hull produces are remeshed toward near-equilateral triangles while every
// vertex stays on the hull's surface.
#pragma once

#include "core/bvh.h"
#include "core/mesh.h"

namespace autocage {

struct NetOptions {
  int subdiv_levels = -1;     // 1:4 levels, 0..8; -1: until the longest edge is below
                              // target_edge (at most 8 levels and 4M faces)
  double target_edge = 0.06;  // target edge length, relative to the model's bbox diagonal
  bool remesh = true;         // split / collapse / flip / smooth toward target_edge
  int remesh_iterations = 6;  // rounds of remeshing
};

struct NetStats {
  int levels = 0;  // subdivision levels applied
  int remesh_splits = 0, remesh_collapses = 0, remesh_flips = 0;
  double min_angle_deg = 0;  // smallest triangle angle after remeshing
};

/// Builds the net on `hull` (closed, convex, outward). `diagonal` scales target_edge.
/// The result is closed, manifold, outward-oriented, and every vertex lies on the hull's surface.
/// Remeshing keeps hull edges sharper than 20 degrees and their corners, except where creases or
/// corners are closer than half the target length (there a few triangles may cut across them).
/// Raises OptionError for options out of range.
Mesh build_net(const Mesh& hull, const NetOptions& options, double diagonal,
               NetStats* stats = nullptr);

/// build_net, unless a face of the remeshed net comes within `clearance` (absolute) of the model
/// (a remeshed net can cut across a sharp hull edge toward it): then the net is the hull
/// subdivided only, on the hull itself, with no more levels than keep it near the size the
/// remesher aimed at. `remeshed` says which it is.
Mesh build_clear_net(const Mesh& hull, const NetOptions& options, double diagonal,
                     const TriangleBvh& model, double clearance, NetStats* stats, bool* remeshed);

}  // namespace autocage
