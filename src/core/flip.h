// Tightening a valid cage at a fixed face count by edge flips. Flipping edge (a, b) between
// faces (a, b, c) and (b, a, d) to (c, d) removes or adds the tetrahedron (a, b, c, d); a flip
// that removes it makes the cage smaller. It is made only if the cage stays valid.
#pragma once

#include "core/bvh.h"
#include "core/geometry.h"
#include "core/mesh.h"

namespace autocage {

struct FlipOptions {
  double min_angle_deg = kMinAngleDeg;  // no flip may create a triangle with a smaller angle
  int rounds = 8;              // passes over the edges (each pass flips the best gains first)
};

struct FlipStats {
  int flips = 0;
  double removed_volume = 0;
};

/// Flips edges of `cage` (closed, manifold, outward, valid around the model of `model`) that
/// lower its volume, largest gain first, when the two new triangles keep `clearance` from the
/// model, meet no other cage triangle, are not slivers, and no model vertex lies in the removed
/// tetrahedron. The cage stays valid; its vertices do not move.
void tighten_by_flips(Mesh& cage, const TriangleBvh& model, double clearance,
                      const FlipOptions& options = {}, FlipStats* stats = nullptr);

}  // namespace autocage
