// Coarsening a valid cage to a face budget while it stays valid: edge collapses in the manner of
// progressive hulls (Sander, Gu, Gortler, Hoppe, Snyder 2000).
#pragma once

#include <memory>

#include "core/mesh.h"

namespace autocage {

struct DecimateOptions {
  int faces = 0;               // target face count; 0 keeps the contracted net as the cage
  double min_angle_deg = 3.0;  // no collapse may create a triangle with a smaller angle
};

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace autocage
