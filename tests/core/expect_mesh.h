// Assertions the core tests make of meshes.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <utility>

#include "core/mesh.h"

namespace autocage {
namespace test {

/// Every directed edge of the faces once, and its reverse once: the mesh is closed and its faces
/// agree on their orientation.
inline void expect_edges_paired(const Mesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const Tri& t : m.F) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u)
        << "open edge " << e.first << "-" << e.second;
  }
}

}  // namespace test
}  // namespace autocage
