// The measures of a cage beside its distances (docs/cage-quality.md): the shape of its triangles
// and its volume against the model's and against the convex hull of the model's vertices.
#pragma once

#include <future>

#include "core/check.h"

namespace autocage::cage_check {

/// Fills out's min_angle_deg and max_aspect_ratio (NaN for a mesh without faces).
void measure_triangle_shapes(const Mesh& cage, CageCheck& out);

/// `given` if valid; else model_volumes(model, with_hull) on a thread of its own, beside the rest
/// of the check (qhull runs on one thread).
std::shared_future<ModelVolumes> volumes_beside(const Mesh& model,
                                                const std::shared_future<ModelVolumes>& given,
                                                bool with_hull);

/// Fills out's model_closed and, when the cage is closed (its edges pair up), volume_ratio
/// (closed models only) and hull_volume_ratio, from out.cage_volume. Waits for `volumes`.
void measure_volumes(const std::shared_future<ModelVolumes>& volumes, bool cage_closed,
                     CageCheck& out);

}  // namespace autocage::cage_check
