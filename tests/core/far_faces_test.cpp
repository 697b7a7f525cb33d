#include "core/far_faces.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/check_distance.h"
#include "core/convex_hull.h"
#include "core/geometry.h"
#include "core/mesh_io.h"

namespace autocage {
namespace {

double distance_to(const TriangleBvh& bvh, const Vec3& p) {
  return std::sqrt(bvh.closest_point(p).distance_sq);
}

// The cow's convex hull spans its concavities (between the legs, under the belly): far points in
// face interiors, and many faces about as far.
TEST(FarFaces, TheFarthestPointIsTheCagesHausdorffDistance) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  const TriangleBvh bvh(cow);
  const Mesh hull = convex_hull(cow.V);
  const double diagonal = bounding_box(cow.V).diagonal();
  const double tolerance = 1e-4 * diagonal;
  const std::vector<FarFace> far = farthest_faces(hull, bvh, 0.5, tolerance);
  ASSERT_GT(far.size(), 1u);
  // The check's search, its own way, to the same tolerance: both within it below the true one.
  const double hausdorff =
      cage_check::measure_cage_to_model(hull, bvh, 4000, tolerance, 1e-12 * diagonal).farthest;
  EXPECT_NEAR(far[0].distance, hausdorff, tolerance);
  for (size_t i = 0; i < far.size(); ++i) {
    const FarFace& f = far[i];
    if (i > 0) {
      EXPECT_LE(f.distance, far[i - 1].distance);
    }
    EXPECT_GE(f.distance, 0.5 * far[0].distance);
    // The point is on its face, and as far as it says.
    const Tri& t = hull.F[f.face];
    EXPECT_LT(point_triangle_distance_sq(f.at, hull.V[t[0]], hull.V[t[1]], hull.V[t[2]]),
              1e-18 * diagonal * diagonal);
    EXPECT_NEAR(distance_to(bvh, f.at), f.distance, 1e-12 * diagonal);
  }
  // No point of a dense sample of every face is further than the farthest found, beyond the
  // tolerance.
  const int n = 24;
  double sampled = 0;
  for (const Tri& t : hull.F) {
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n - i; ++j) {
        const Vec3 p = hull.V[t[0]] + (hull.V[t[1]] - hull.V[t[0]]) * (double(i) / n) +
                       (hull.V[t[2]] - hull.V[t[0]]) * (double(j) / n);
        sampled = std::max(sampled, distance_to(bvh, p));
      }
    }
  }
  EXPECT_LE(sampled, far[0].distance + tolerance);
  EXPECT_GT(sampled, far[0].distance - 0.05 * far[0].distance);  // the sample comes near it
}

TEST(FarFaces, AFractionOfOneGivesTheFarthestFaceAlone) {
  const Mesh cow = read_mesh(AUTOCAGE_ASSETS "/cow.off");
  const TriangleBvh bvh(cow);
  const Mesh hull = convex_hull(cow.V);
  const double tolerance = 1e-4 * bounding_box(cow.V).diagonal();
  const std::vector<FarFace> all = farthest_faces(hull, bvh, 0.5, tolerance);
  const std::vector<FarFace> top = farthest_faces(hull, bvh, 1.0, tolerance);
  ASSERT_EQ(top.size(), 1u);
  EXPECT_NEAR(top[0].distance, all[0].distance, tolerance);
  EXPECT_TRUE(farthest_faces(Mesh{}, bvh, 0.5, tolerance).empty());
}

}  // namespace
}  // namespace autocage
