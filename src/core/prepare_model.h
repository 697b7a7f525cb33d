// A model as every consumer takes it (the pipeline, the check, the viewer, the Python module):
// its surface only, each triangle once, in a frame of ordinary size. Vertices no face uses are not
// part of the surface; a face repeated (the same corners in the same cyclic order) adds nothing
// to it but makes every query near it see each copy; coordinates of 1e-300 or 1e300, or far from
// the origin, leave no room for the products and tolerances of the geometry. The frame is an exact
// similarity, so a cage made in it and mapped back is the cage of the model itself.
#pragma once

#include <string>

#include "core/mesh.h"

namespace autocage {

/// The exact similarity from a model's coordinates to its frame: frame = (model - offset) * 2^
/// exponent. The offset is 0 on an axis unless every coordinate within kFrameReach of the model's
/// box is within a factor 2 of it (then each difference is exact, Sterbenz's lemma), and the scale
/// is a power of two, so the frame holds the model's points exactly (but for coordinates nearer 0
/// than 2^-1022 of the frame, which no double holds). A point mapped back is rounded once.
struct ModelFrame {
  Vec3 offset = Vec3::Zero();
  int exponent = 0;

  bool identity() const { return exponent == 0 && offset.isZero(); }
  Vec3 to_frame(const Vec3& p) const;
  Vec3 to_model(const Vec3& p) const;
  Mesh to_frame(Mesh mesh) const;
  Mesh to_model(Mesh mesh) const;
  /// A length and a volume of the frame in the model's units: infinite when they overflow.
  double length_to_model(double length) const;
  double volume_to_model(double volume) const;
};

/// How far beyond the model's box, in multiples of its longest extent, a point maps exactly: the
/// cages, shells and hulls the pipeline makes stay far nearer.
constexpr double kFrameReach = 32;

/// The frame of a model whose box (of the vertices its faces use) is `box`. Its exponent is a
/// multiple of 8 that brings the longest extent into [1/8, 32): models of ordinary size keep their
/// coordinates, and so their cages, reports and displays, unchanged. Raises InputError("", ...)
/// for an empty box, one of no extent, or one whose extent overflows.
ModelFrame model_frame(const Aabb& box);

/// What preparing a model changed, for messages.
struct ModelPreparation {
  ModelFrame frame;
  int duplicate_faces = 0;  // dropped: the corners of a face kept, in the same cyclic order
  int unused_vertices = 0;  // dropped: no face uses them (those of dropped faces only are
                            // dropped too, and not counted)
  /// One line saying what was dropped ("" when nothing was): "model: 3 vertices that no face
  /// uses, 12 duplicate faces ignored".
  std::string summary() const;
};

struct PreparedModel {
  Mesh mesh;  // in preparation.frame
  ModelPreparation preparation;
};

/// The model's surface in its frame. Faces are compared by their corners' positions: a face
/// whose corners are those of an earlier face in the same cyclic order (whatever corner comes
/// first) is dropped. A copy of opposite orientation is kept: the pair bounds a sheet of no volume
/// (a two-sided wall), which the model's edge counts and volume see, and a triangle is then held
/// by at most two faces, which bounds what any query near it meets. The faces kept keep their
/// order and corners, the vertices kept their order: a model with nothing to drop in a frame of
/// identity is returned as it was. Raises InputError("", ...) for no faces, a non-finite
/// coordinate, an index out of range, or no extent (model_frame).
PreparedModel prepare_model(Mesh model);

/// Does some face have area, at any scale (a cross product of edges brought to unit size, which
/// neither underflows at 1e-300 nor overflows at 1e300)?
bool has_area(const Mesh& mesh);

}  // namespace autocage
