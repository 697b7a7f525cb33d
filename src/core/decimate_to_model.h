// Coarsening a valid cage to a face budget by edge collapses that consult the model: a collapse
// may move the cage inward, toward the model, as long as the cage stays valid around it. Stepped
// batch by batch (begin, step, done), or run to the end by decimate_to_model. At the budget,
// lower_farthest trades faces where the cage is farthest from the model for faces elsewhere.
#pragma once

#include <memory>

#include "core/bvh.h"
#include "core/decimate.h"
#include "core/geometry.h"
#include "core/mesh.h"

namespace autocage {

/// The target an unset ModelDecimateOptions::target means, in clearances. A fan whose vertex sits
/// on the target still keeps the clearance over a convex part that its faces span as chords, so
/// fewer placements are refused or lifted, and the cage's largest distances are smaller.
constexpr double kTargetClearances = 3.0;

struct ModelDecimateOptions {
  int faces = 0;               // target face count (a closed cage has an even count: an odd
                               // budget gives one face fewer)
  double clearance = 0.0025;   // least distance of a new face from the model, relative to the
                               // model's bbox diagonal
  double min_angle_deg = kMinAngleDeg;  // no collapse may create a triangle with a smaller angle
  // Distance from the model that the placement aims at, relative to the diagonal: the quadrics
  // are of the planes tangent to the model's offset surface at that distance (0: kTargetClearances
  // times the clearance).
  double target = 0;
  // The quadric's minimum is moved back to within this many edge lengths of the edge's midpoint
  // (no spike along a thin wedge of planes).
  double reach = 1.0;
  // The highest lift of a placement, in clearances, until every edge waits above the budget.
  double max_lift = 4.0;
  // Weight, against the quadric's error, of the fan's bulge across a concavity (see
  // decimate_to_model.cpp), which the quadric does not see.
  double bulge = 1.25;
};

struct ModelDecimateStats {
  int collapses = 0;
  int hull_collapses = 0;     // of those, at the progressive hull's placement
  int attempts = 0;           // placements tested
  int refused_link = 0;       // edges whose collapse would break manifoldness
  int refused_shape = 0;      // placements refused: a new triangle would turn over or be a sliver
  int refused_crossing = 0;   // a new triangle would meet the rest of the cage
  int refused_clearance = 0;  // a new triangle would come within the clearance of the model
  int refused_swept = 0;      // a piece of the model would be left outside the cage
  int stuck = 0;              // edges with no placement left (they wait until their star changes)
  bool unbounded = false;     // every edge waited above the budget once: lifts and the
                              // progressive hull then went as far as they could
};

/// The collapses in progress (not copyable; mesh() gives the cage as it is).
class ModelDecimation {
 public:
  /// `cage`: closed, manifold, outward, valid around the model of `model` (whose bbox diagonal is
  /// `diagonal`) and at least the clearance away from it. The BVH must outlive the decimation.
  ModelDecimation(const Mesh& cage, const TriangleBvh& model, const ModelDecimateOptions& options,
                  double diagonal);
  ~ModelDecimation();
  ModelDecimation(ModelDecimation&&) noexcept;
  ModelDecimation& operator=(ModelDecimation&&) noexcept;

  /// Makes up to `max_collapses` collapses, cheapest first; returns how many it made (0: done).
  int step(int max_collapses);
  /// The budget is met, or no collapse is allowed.
  bool done() const;
  int faces() const;
  /// The cage as it is now: closed, manifold, outward, valid around the model.
  Mesh mesh() const;
  ModelDecimateStats stats() const;
  /// The next `most` collapses the decimation will try, cheapest first (their cost is the
  /// collapse's price: the quadric error toward the offset surface with the added volume), for a
  /// viewer to show; a collapse may still be refused when it is tried.
  std::vector<QueuedCollapse> next_collapses(int most) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// Collapses edges of `cage` until it has `options.faces` faces (or one fewer for an odd budget)
/// or no collapse is allowed. Each collapse replaces the faces around the edge's ends by a fan
/// around a new vertex; it is made only if the fan keeps the clearance from the model, meets no
/// other face of the cage, keeps the cage manifold, flips no face, creates no sliver, and leaves
/// no piece of the model outside the cage. The new vertex is placed where the fan best follows
/// the model's offset surface (the quadrics of its tangent planes, Garland and Heckbert 1997),
/// within `options.reach` edge lengths of the edge, or lifted outward from there; the progressive
/// hull's placement (decimate.h), which contains the old cage, is the last resort, so the budget
/// is met wherever the progressive hull would meet it.
Mesh decimate_to_model(const Mesh& cage, const TriangleBvh& model,
                       const ModelDecimateOptions& options, double diagonal,
                       ModelDecimateStats* stats = nullptr);

/// lower_farthest() splits a face 1:3 at its farthest point unless that point's smallest
/// barycentric coordinate is below this; then it splits the edge across from it at its midpoint.
constexpr double kFarFaceSplitFraction = 0.1;
/// The tolerance of the farthest points lower_farthest() finds, relative to the diagonal.
constexpr double kFarFaceTolerance = 1e-4;

struct LowerOptions {
  int rounds = 0;           // rounds of splits and collapses back (0: none)
  int faces_per_round = 4;  // faces split in a round, the farthest first
  double fraction = 0.7;    // only faces with a point this near the cage's farthest are split
};

struct LowerStats {
  int rounds = 0;     // rounds kept
  int splits = 0;     // faces split in them
  double before = 0;  // the cage's farthest point from the model, relative to the diagonal
  double after = 0;
};

/// Brings the cage's farthest points nearer the model at the same face count. Each round splits
/// the faces farthest from the model (far_faces.h) at their farthest points, moves each new
/// vertex toward the model along the line to its nearest model point (to the target distance,
/// or three, two or one quarter of the way) as far as the cage stays valid (a split whose vertex
/// cannot move is dropped and the round made again without it), then collapses other
/// edges back to the face count as decimate_to_model does (with `collapses`' options), none at a
/// new vertex. A round is kept only if the cage's farthest point came nearer; the first that does
/// not ends them. The cage: as decimate_to_model takes it.
Mesh lower_farthest(const Mesh& cage, const TriangleBvh& model, const LowerOptions& options,
                    const ModelDecimateOptions& collapses, double diagonal,
                    LowerStats* stats = nullptr);

}  // namespace autocage
