#include "python/arrays.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/errors.h"

namespace autocage::python {

namespace py = pybind11;

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
static_assert(sizeof(Tri) == 3 * sizeof(int), "Tri must be three packed ints");

constexpr py::ssize_t kMaxRows = std::numeric_limits<int>::max();

std::string at_row(py::ssize_t row) { return " (row " + std::to_string(row) + ")"; }

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    s += (k ? ", " : "") + std::to_string(a.shape(k));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// How the readers quote a coordinate: the number as written ("nan", "inf", "-inf", "0.5").
std::string number_text(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  return std::string(buf, end);
}

py::array as_array(const py::handle& object, const std::string& name) {
  try {
    return py::module_::import("numpy").attr("asarray")(object);
  } catch (py::error_already_set& e) {
    std::string why = e.what();
    why = why.substr(0, why.find('\n'));
    throw InputError(name, "not an array (" + why + ")");
  }
}

// Rows of an array meant to be #rows x 3: an empty list (shape (0,)) has none.
py::ssize_t rows_of(const py::array& a) { return a.ndim() == 1 && a.size() == 0 ? 0 : a.shape(0); }

std::vector<Vec3> read_points(const py::handle& V, const std::string& name) {
  const py::array a = as_array(V, name);
  const py::ssize_t rows = rows_of(a);
  if (rows == 0) return {};
  if (a.ndim() != 2) {
    throw InputError(name, "expected a #V x 3 array of positions, got shape " + shape_text(a));
  }
  if (a.shape(1) != 3) {
    throw InputError(name,
                     "vertex needs 3 coordinates, found " + std::to_string(a.shape(1)) + at_row(0));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw InputError(
        name, "coordinates must be real numbers, got dtype " + std::string(py::str(a.dtype())));
  }
  if (rows > kMaxRows) throw InputError(name, "too many vertices");
  const auto doubles = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<Vec3> points(static_cast<size_t>(rows));
  std::memcpy(static_cast<void*>(points.data()), doubles.data(), points.size() * sizeof(Vec3));
  for (py::ssize_t r = 0; r < rows; ++r) {
    for (int k = 0; k < 3; ++k) {
      const double x = points[r][k];
      if (!std::isfinite(x)) {
        throw InputError(name, "coordinate '" + number_text(x) + "' is not finite" + at_row(r));
      }
    }
  }
  return points;
}

// Indices of type T (int64_t or uint64_t, whichever holds the array's values) into `nv` vertices.
template <class T>
std::vector<Tri> read_indices(const py::array& a, long nv, const std::string& name) {
  const auto values = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  const T* data = values.data();
  std::vector<Tri> faces(static_cast<size_t>(a.shape(0)));
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const T i = data[3 * f + k];
      bool negative = false;
      if constexpr (std::is_signed_v<T>) negative = i < 0;
      if (negative || static_cast<uint64_t>(i) >= static_cast<uint64_t>(nv)) {
        throw InputError(name, "vertex index '" + std::to_string(i) + "' out of range [0, " +
                                   std::to_string(nv) + ")" + at_row(f));
      }
      faces[f][k] = static_cast<int>(i);
    }
  }
  return faces;
}

std::vector<Tri> read_faces(const py::handle& F, long nv, const std::string& name) {
  const py::array a = as_array(F, name);
  const py::ssize_t rows = rows_of(a);
  if (rows == 0) return {};
  if (a.ndim() != 2) {
    throw InputError(name, "expected a #F x 3 array of vertex indices, got shape " + shape_text(a));
  }
  if (a.shape(1) < 3) {
    throw InputError(name, "face with " + std::to_string(a.shape(1)) +
                               " vertices (at least 3 needed)" + at_row(0));
  }
  if (a.shape(1) > 3) {
    throw InputError(name, "face with " + std::to_string(a.shape(1)) +
                               " vertices (the arrays hold triangles only)" + at_row(0));
  }
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    throw InputError(
        name, "vertex indices must be integers, got dtype " + std::string(py::str(a.dtype())));
  }
  if (rows > kMaxRows) throw InputError(name, "too many faces");
  if (kind == 'u' && a.itemsize() == 8) return read_indices<uint64_t>(a, nv, name);
  return read_indices<int64_t>(a, nv, name);
}

}  // namespace

std::vector<Vec3> to_points(const py::handle& V, const std::string& name) {
  std::vector<Vec3> points = read_points(V, name);
  if (points.empty()) throw InputError(name, "no vertices");
  return points;
}

Mesh to_mesh(const py::handle& V, const py::handle& F, const std::string& V_name,
             const std::string& F_name) {
  // The readers' order: every position, every face, then the mesh as a whole.
  Mesh mesh;
  mesh.V = read_points(V, V_name);
  mesh.F = read_faces(F, static_cast<long>(mesh.V.size()), F_name);
  if (mesh.F.empty()) {
    if (mesh.V.empty()) throw InputError(V_name + ", " + F_name, "no vertices and no faces");
    throw InputError(F_name, "no faces (" + std::to_string(mesh.V.size()) + " vertices only)");
  }
  bool has_area = false;
  for (int f = 0; f < static_cast<int>(mesh.F.size()) && !has_area; ++f) {
    has_area = face_area(mesh, f) > 0;
  }
  if (!has_area) {
    throw InputError(F_name,
                     "all " + std::to_string(mesh.F.size()) + " faces are degenerate (zero area)");
  }
  return mesh;
}

py::array_t<double> from_points(const std::vector<Vec3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  std::memcpy(a.mutable_data(), points.data(), points.size() * sizeof(Vec3));
  return a;
}

py::array_t<int> from_faces(const std::vector<Tri>& faces) {
  py::array_t<int> a({static_cast<py::ssize_t>(faces.size()), py::ssize_t{3}});
  std::memcpy(a.mutable_data(), faces.data(), faces.size() * sizeof(Tri));
  return a;
}

}  // namespace autocage::python
