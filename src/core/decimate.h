// Coarsening a valid cage to a face budget while it stays valid: edge collapses in the manner of
// progressive hulls (Sander, Gu, Gortler, Hoppe, Snyder 2000).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/collapse_placement.h"
#include "core/geometry.h"
#include "core/mesh.h"

namespace autocage {

struct DecimateOptions {
  int faces = 0;               // target face count; 0 keeps the contracted net as the cage
  double min_angle_deg = kMinAngleDeg;  // no collapse may create a triangle with a smaller angle
  // A convex region the new vertices keep to: the points on the outer side (n . x >= d) of every
  // plane, so each n points into the region (empty: anywhere). The placement is then a
  // least-volume point outside the star's planes and inside these. If every edge waits above the
  // budget, the region is dropped and the collapses go on as they would without it.
  std::vector<PlacementPlane> bound;
};

/// The region inside the convex, outward mesh `hull` grown by `margin`, as DecimateOptions::bound
/// holds it: each face's plane moved out by the margin (so a point may lie up to the margin
/// beyond every face plane, further than the margin from the hull near its corners), and further
/// if `cage` (the cage the decimation starts from) needs it, so that the region holds the cage.
/// Coplanar faces give one plane.
std::vector<PlacementPlane> containing_planes(const Mesh& hull, const Mesh& cage, double margin);

struct DecimateStats {
  int collapses = 0;
  int refused = 0;        // collapses refused, for any of the reasons below or the link condition
  int refused_shape = 0;  // of those: a new triangle would flip or be a sliver
  int refused_crossing = 0;  // a new triangle would meet the rest of the cage
  double added_volume = 0;   // total volume the collapses added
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

/// A collapse of edge (a, b) of the cage as it stands into the point `placement`.
struct QueuedCollapse {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // the edge's ends
  Vec3 placement = Vec3::Zero();            // where the new vertex goes
  double cost = 0;  // its price: the volume it adds (the hull decimation), or the model-aware
                    // decimation's price of it
};

/// The `most` cheapest of two halves' queued collapses, cheapest first (a's before b's at equal
/// cost): what a decimation in two halves at once shows as its next collapses.
std::vector<QueuedCollapse> cheapest_of(std::vector<QueuedCollapse> a,
                                        const std::vector<QueuedCollapse>& b, int most);

/// What collapsing edge (u, v) of `cage` (closed, manifold) would do, priced as decimate_cage
/// prices it (up to rounding: a decimation in progress sums its faces in another order); nullopt if
/// the edge cannot collapse (it is not on two faces, no placement lies outside every plane, or two
/// faces around it face apart). A collapse may still be refused when it is made (the link
/// condition, a flipped or thin triangle, a crossing).
std::optional<QueuedCollapse> price_collapse(const Mesh& cage, const DecimateOptions& options,
                                             int u, int v);

/// decimate_cage() in steps of a few collapses, for a viewer to show. The collapses, and the cage
/// they end with, are the same however the decimation is stepped.
class CageDecimation {
 public:
  CageDecimation(const Mesh& cage, const DecimateOptions& options);
  ~CageDecimation();
  CageDecimation(CageDecimation&&) noexcept;
  CageDecimation& operator=(CageDecimation&&) noexcept;

  /// Makes up to `most` more collapses (most >= 1); returns how many it made.
  int step(int most);
  /// No collapse is left: the cage has options.faces faces or fewer, or nothing can collapse.
  bool done() const;
  int faces() const;  // of the cage as it stands
  Mesh mesh() const;  // the cage as it stands
  DecimateStats stats() const;
  /// The next `most` collapses to be tried, in the order step() would try them if every one
  /// were refused (a collapse changes the costs around it): the first is the one step() tries
  /// next. The queue is cheapest first by the costs it holds, and an edge whose neighbourhood
  /// changed is priced again when it comes up, so it may come later at a lower cost. Leaves the
  /// decimation as it was.
  std::vector<QueuedCollapse> next_collapses(int most) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace autocage
