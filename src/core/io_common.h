// What the mesh format units (obj_io, off_io, stl_io, ...) share besides text scanning: the
// checks every reader ends with, growth of vectors whose final size the file does not vouch for,
// the whole-file read, and the writers' check of what they are given.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/memory.h"
#include "core/mesh.h"

namespace autocage {

/// The checks every reader shares once the mesh is built: InputError naming `name` if the mesh
/// has no faces or no face with area.
Mesh finish_mesh(Mesh mesh, const std::string& name);

/// vector::reserve with the first `backed` elements of the new block backed at once.
template <class T>
void reserve_backed(std::vector<T>& v, size_t n, size_t backed) {
  if (n <= v.capacity()) return;
  std::vector<T> larger;
  larger.reserve(n);
  back_at_once(larger.data(), std::min(n, backed) * sizeof(T));
  larger.insert(larger.end(), v.begin(), v.end());
  v.swap(larger);
}

/// vector::push_back for a vector of unknown final size, growing through reserve_backed.
template <class T>
void push_back_backed(std::vector<T>& v, const T& x) {
  if (v.size() == v.capacity()) {
    const size_t n = std::max<size_t>(1024, 2 * v.capacity());
    reserve_backed(v, n, n);
  }
  v.push_back(x);
}

/// Two corners of a polygon that name the same vertex, as positions first < second in its list.
struct RepeatedCorner {
  int first = -1, second = -1;
  bool found() const { return first >= 0; }
};

/// For a polygon of 4 or more `corners`, two that name the same vertex once each repeat of the
/// corner just before it (cyclically) is dropped. Such a polygon is not simple (the same boundary
/// listed twice, or loops pinched at a vertex) and no triangulation of it is the surface, so the
/// readers refuse it. A repeat of the corner just before is only a zero-length edge (some writers
/// pad triangles into quads so, "1 2 3 3") and is kept, as in a triangle.
RepeatedCorner find_repeated_corner(const int* corners, size_t count);

/// What is wrong with a polygon find_repeated_corner refused, `vertex` as the file numbers it.
std::string repeated_corner_problem(const RepeatedCorner& repeat, long vertex);

/// A whole file in one buffer.
struct FileBytes {
  std::unique_ptr<char[]> data;
  size_t size = 0;
};

/// Reads the file at `path`: sized from fstat and filled by read(), with no copy through a stream
/// buffer and no zeroing. InputError naming the file if it cannot be opened or read.
FileBytes read_file_bytes(const std::string& path);

/// Error unless every coordinate is finite and every index is in range.
void check_writable(const Mesh& mesh);

}  // namespace autocage
