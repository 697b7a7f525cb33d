// Cage coordinates: bind a model's points to a closed triangle cage once, then move the points
// with the cage as often as needed. Two kinds:
//  - mean value coordinates (Ju, Schaefer, Warren 2005): x = sum_i w_i(x) v_i, reproduce every
//    affine map of the cage;
//  - Green coordinates (Lipman, Levin, Cohen-Or 2008): x = sum_i phi_i(x) v_i + sum_j psi_j(x)
//    s_j n_j, reproduce similarities and keep the deformation quasi-conformal.
// Binding is a dense precompute (#points x (#cage vertices [+ #cage faces for Green])); deforming
// is a dense product, cheap enough for every frame of an interactive session.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "core/mesh.h"

namespace autocage {

enum class CoordinateType { MeanValue, Green };

/// "mvc" or "green" (the CLI's spelling).
const char* coordinate_type_name(CoordinateType type);

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Points bound to a rest cage; valid for any cage with the same faces and moved vertices.
struct CageBinding {
  CoordinateType type = CoordinateType::MeanValue;
  Mesh cage;  // the rest cage the points were bound to
  /// #points rows. Row p holds point p's #V vertex weights (mean value weights, which sum to 1, or
  /// Green's phi), then for Green its #F face weights psi (one per face's scaled normal).
  RowMatrixXd weights;

  int num_points() const { return static_cast<int>(weights.rows()); }
  int num_cage_vertices() const { return static_cast<int>(cage.V.size()); }
  int num_cage_faces() const { return static_cast<int>(cage.F.size()); }
  /// #points by #V.
  auto vertex_weights() const { return weights.leftCols(num_cage_vertices()); }
  /// #points by #F for Green, #points by 0 for mean value coordinates.
  auto face_weights() const { return weights.rightCols(weights.cols() - num_cage_vertices()); }
};

/// Binds points to a closed, outward-oriented cage (CCW faces seen from outside). The points
/// should lie inside the cage; points on its surface are handled (they follow the surface).
/// Runs in parallel over points; the result does not depend on the thread count.
/// Raises InputError("cage", ...) for an empty, open, non-manifold or inconsistently oriented
/// cage, a bad index or a degenerate face; OptionError for a non-finite point.
CageBinding bind_to_cage(const std::vector<Vec3>& points, const Mesh& cage, CoordinateType type);

/// The bound points moved by `deformed_cage`, in the order they were bound. The deformed cage
/// must have the rest cage's faces (same list, same order) and vertex count: OptionError if not.
std::vector<Vec3> deform(const CageBinding& binding, const Mesh& deformed_cage);

/// Per-frame form of deform(): writes the moved points into `out` (resized only if its size is
/// wrong). Allocates nothing once `out` has the right size, except a (#V + #F) x 3 buffer kept per
/// calling thread and grown on first use. `cage_vertices`: the deformed cage's #V positions, with
/// the binding's faces. OptionError if the vertex count differs from the rest cage's.
void deform_into(const CageBinding& binding, const std::vector<Vec3>& cage_vertices,
                 std::vector<Vec3>& out);

/// Green's stretch factor s_j for each face: how much face j's edges are stretched from `rest` to
/// `deformed` (1 for a rigid motion, k for a uniform scale by k). `deformed` has rest's #V.
std::vector<double> green_stretch_factors(const Mesh& rest, const std::vector<Vec3>& deformed);

/// Writes the binding (header with format version and sizes, rest cage, weights) to a binary file,
/// atomically. Raises IoError.
void save_binding(const std::string& path, const CageBinding& binding);

/// Reads a binding written by save_binding. Raises InputError(path, ...) for a file that is not a
/// binding, a version this build does not read, inconsistent sizes, bad data, truncation or
/// trailing bytes; IoError if it cannot be read.
CageBinding load_binding(const std::string& path);

}  // namespace autocage
