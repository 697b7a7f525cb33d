// NumPy arrays to and from the core's meshes. Every array a caller passes is checked as the mesh
// readers check a file, with the readers' messages: the array's name stands where the file's
// would, "(row N)" (from 0) where the line would. The checks raise autocage::InputError, which
// the module turns into ValueError.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "core/mesh.h"

namespace autocage::python {

/// `V`: anything numpy.asarray makes a #V x 3 array of real numbers (converted to float64), every
/// coordinate finite. `name` names it in messages ("V", "CV"). At least one row.
std::vector<Vec3> to_points(const pybind11::handle& V, const std::string& name);

/// A mesh from `V` (as to_points) and `F`, a #F x 3 integer array of indices into V's rows: as
/// read_mesh would take it (at least one face, not every face of zero area).
Mesh to_mesh(const pybind11::handle& V, const pybind11::handle& F, const std::string& V_name,
             const std::string& F_name);

/// #points x 3 float64.
pybind11::array_t<double> from_points(const std::vector<Vec3>& points);
/// #F x 3 int32.
pybind11::array_t<int> from_faces(const std::vector<Tri>& faces);

}  // namespace autocage::python
