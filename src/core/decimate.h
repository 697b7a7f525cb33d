// Coarsening a valid cage to a face budget while it stays valid: edge collapses in the manner of
// progressive hulls (Sander, Gu, Gortler, Hoppe, Snyder 2000).
#pragma once

#include "core/mesh.h"

namespace autocage {

struct DecimateOptions {
  int faces = 0;                // target face count; 0 keeps the contracted net as the cage
  double min_angle_deg = 3.0;   // no collapse may create a triangle with a smaller angle
  // Most contraction iterations that settle the coarse cage after decimation, and again after
  // the flips (0: none). Over the seven assets at 300 faces, caps of 20 and 30 gave the median
  // volume and Hausdorff distance that 300 gave (with 20 iterations on the net as well: volume to
  // hull 0.547 and Hausdorff 0.0516); on 51k to 73k-face models the stage took from as long to a
  // third less time.
  int refine_iterations = 20;
};

struct DecimateStats {
  int collapses = 0;
  int refused = 0;        // collapses refused, for any of the reasons below or the link condition
  int refused_shape = 0;  // of those: a new triangle would flip or be a sliver
  int refused_crossing = 0;   // a new triangle would meet the rest of the cage
  double added_volume = 0;    // total volume the collapses added
};

/// Collapses edges of `cage` (closed, manifold, outward, valid around a model) until it has at
/// most `options.faces` faces or no collapse is allowed. Each collapse puts the new vertex on the
/// outer side of every plane of the faces it replaces, at the place that adds the least volume
/// (a 3D linear program), so the new cage contains the old one: the model stays inside and no
/// nearer than it was (a path from the model to a new face crosses the old cage), so the model
/// itself is never consulted. A collapse is refused if it would break manifoldness, make a
/// triangle meet another or create a sliver. The result is closed, manifold and outward.
Mesh decimate_cage(const Mesh& cage, const DecimateOptions& options,
                   DecimateStats* stats = nullptr);

}  // namespace autocage
