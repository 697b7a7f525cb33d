#include "core/mesh.h"

#include <gtest/gtest.h>

namespace autocage {
namespace {

Mesh unit_tetrahedron() {
  Mesh m;
  m.V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.F = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(Mesh, SignedVolumeOfOutwardTetrahedronIsPositive) {
  EXPECT_NEAR(signed_volume(unit_tetrahedron()), 1.0 / 6.0, 1e-12);
}

TEST(Mesh, SubdivisionKeepsSurfaceAndQuadruplesFaces) {
  Mesh t = unit_tetrahedron();
  Mesh s = subdivide_midpoint(t);
  EXPECT_EQ(s.F.size(), 16u);
  EXPECT_EQ(s.V.size(), 4u + 6u);
  EXPECT_NEAR(signed_volume(s), signed_volume(t), 1e-12);
  EXPECT_NEAR(surface_area(s), surface_area(t), 1e-12);
  EXPECT_EQ(unique_edges(s).size(), 24u);
}

}  // namespace
}  // namespace autocage
