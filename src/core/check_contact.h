// Check 5 of the cage (docs/cage-quality.md): no contact with the model, and the exact smallest
// distance between the two surfaces.
#pragma once

#include "core/bvh.h"
#include "core/check.h"

namespace autocage::cage_check {

/// Fills out.contact_faces: the cage faces within `clearance` (absolute; 0: touching or crossing)
/// of the model. Returns the distance between the surfaces, exactly, if it is below r =
/// max(bound, clearance); infinity if it is above r or the model has no faces (one equal to r,
/// to rounding, may come out either way). bound: an upper bound on that distance, such as the
/// least distance to the model of a point of the cage. slack: absolute, above the rounding of a
/// distance.
double measure_contact(const Mesh& cage, const TriangleBvh& model_bvh, double bound,
                       double clearance, double slack, CageCheck& out);

}  // namespace autocage::cage_check
