#include "core/bounding_volume.h"

#include <gtest/gtest.h>

#include <random>

#include "core/geometry.h"
#include "expect_mesh.h"
#include "test_meshes.h"

namespace autocage {
namespace {

Mat3 some_rotation() {
  return (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) *
          Eigen::AngleAxisd(-0.4, Vec3(0, 1, 0)))
      .toRotationMatrix();
}

void expect_rotation(const Mat3& r) {
  EXPECT_TRUE((r.transpose() * r).isApprox(Mat3::Identity(), 1e-12));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

void expect_contains_all(const Box& box, const std::vector<Vec3>& points) {
  const double eps = 1e-9 * bounding_box(points).diagonal();
  for (const Vec3& p : points) EXPECT_TRUE(box.contains(p, eps)) << p.transpose();
}

TEST(BoundingVolume, AabbOfBoxIsTheBox) {
  Mesh m = test::make_box(Vec3(-1, 2, 3), Vec3(4, 5, 7));
  Box b = fit_box(m.V, {}, BvType::Aabb);
  EXPECT_TRUE(b.center.isApprox(Vec3(1.5, 3.5, 5)));
  EXPECT_TRUE(b.half.isApprox(Vec3(2.5, 1.5, 2)));
  EXPECT_TRUE(b.axes.isIdentity());
  EXPECT_NEAR(b.volume(), 5 * 3 * 4, 1e-12);
  expect_contains_all(b, m.V);
}

TEST(BoundingVolume, CornersFollowIndexBits) {
  Box b;
  b.center = Vec3(1, 1, 1);
  b.half = Vec3(1, 2, 3);
  auto c = b.corners();
  EXPECT_TRUE(c[0].isApprox(Vec3(0, -1, -2)));
  EXPECT_TRUE(c[7].isApprox(Vec3(2, 3, 4)));
  EXPECT_TRUE(c[1].isApprox(Vec3(2, -1, -2)));
  EXPECT_TRUE(c[4].isApprox(Vec3(0, -1, 4)));
  for (const Vec3& p : c) EXPECT_TRUE(b.contains(p, 1e-12));
  EXPECT_FALSE(b.contains(Vec3(2.1, 0, 0)));
  EXPECT_TRUE(b.inflated(0.2).contains(Vec3(2.1, 0, 0)));
  EXPECT_TRUE(b.inflated(0.5).half.isApprox(Vec3(1.5, 2.5, 3.5)));
}

TEST(BoundingVolume, ObbOfRotatedBoxRecoversItAndBeatsAabb) {
  const Mat3 r = some_rotation();
  Mesh m = test::transformed(test::make_box(Vec3(0, 0, 0), Vec3(4, 2, 1)), r, Vec3(3, -1, 2));
  Box obb = fit_box(m.V, {}, BvType::Obb);
  Box aabb = fit_box(m.V, {}, BvType::Aabb);
  expect_rotation(obb.axes);
  expect_contains_all(obb, m.V);
  expect_contains_all(aabb, m.V);
  EXPECT_NEAR(obb.volume(), 8.0, 1e-9);
  EXPECT_LT(obb.volume(), aabb.volume());
  // Sorted by decreasing variance: the longest side first.
  EXPECT_NEAR(obb.half[0], 2.0, 1e-9);
  EXPECT_NEAR(obb.half[1], 1.0, 1e-9);
  EXPECT_NEAR(obb.half[2], 0.5, 1e-9);
  EXPECT_NEAR(std::abs(obb.axes.col(0).dot(r.col(0))), 1.0, 1e-9);
  EXPECT_TRUE(obb.center.isApprox(r * Vec3(2, 1, 0.5) + Vec3(3, -1, 2), 1e-9));
}

TEST(BoundingVolume, ObbCentreIsMidRangeNotMean) {
  // Many points at one end pull the mean, not the box.
  std::vector<Vec3> pts = {Vec3(10, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 0.5),
                           Vec3(0, 0, -0.5)};
  for (int i = 0; i < 20; ++i) pts.emplace_back(0.01 * i, 0, 0);
  Box b = fit_box(pts, {}, BvType::Obb);
  expect_contains_all(b, pts);
  expect_rotation(b.axes);
  EXPECT_NEAR(b.volume(), 10 * 2 * 1, 1e-6);
}

TEST(BoundingVolume, SubsetSelectsPoints) {
  std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(5, 5, 5)};
  Box b = fit_box(pts, {0, 1}, BvType::Aabb);
  EXPECT_TRUE(b.half.isApprox(Vec3(0.5, 0.5, 0.5)));
  EXPECT_FALSE(b.contains(pts[2]));
}

TEST(BoundingVolume, DegenerateSetsGiveZeroExtentsNotNan) {
  const std::vector<std::vector<Vec3>> sets = {
      {Vec3(1, 2, 3)},
      {Vec3(1, 2, 3), Vec3(1, 2, 3), Vec3(1, 2, 3)},
      {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2), Vec3(3, 3, 3)},
      {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1), Vec3(1, 1, 1), Vec3(0.3, 0.2, 1)},
  };
  const int zero_dims[] = {3, 3, 2, 1};
  for (size_t s = 0; s < sets.size(); ++s) {
    for (BvType type : {BvType::Aabb, BvType::Obb}) {
      Box b = fit_box(sets[s], {}, type);
      ASSERT_TRUE(b.center.allFinite() && b.axes.allFinite() && b.half.allFinite()) << s;
      expect_rotation(b.axes);
      for (const Vec3& p : sets[s]) EXPECT_TRUE(b.contains(p, 1e-9));
      if (type == BvType::Obb) {
        int zeros = 0;
        for (int k = 0; k < 3; ++k) zeros += b.half[k] < 1e-9;
        EXPECT_EQ(zeros, zero_dims[s]) << s;
        EXPECT_NEAR(b.volume(), 0, 1e-12);
      }
    }
  }
}

TEST(BoundingVolume, RandomCloudsAreContained) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Vec3> pts;
    Vec3 scale(3, 1, 0.2);
    for (int i = 0; i < 300; ++i)
      pts.push_back(some_rotation() * Vec3(g(rng), g(rng), g(rng)).cwiseProduct(scale) +
                    Vec3(1e3, 0, 0));
    Box b = fit_box(pts, {}, BvType::Obb);
    expect_rotation(b.axes);
    expect_contains_all(b, pts);
    EXPECT_GE(b.half[0], b.half[2]);
  }
}

TEST(BoundingVolume, AssetsAreContainedAndObbIsNoLargerThanNeeded) {
  for (const std::string& name : test::asset_names()) {
    SCOPED_TRACE(name);
    const Mesh m = test::read_asset(name);
    Box aabb = fit_box(m.V, {}, BvType::Aabb);
    Box obb = fit_box(m.V, {}, BvType::Obb);
    expect_contains_all(aabb, m.V);
    expect_contains_all(obb, m.V);
    expect_rotation(obb.axes);
    EXPECT_GE(obb.half[0] + 1e-9, obb.half[2]);
    // Rotating the model does not change its OBB's volume (PCA follows the model).
    Mesh r = test::transformed(m, some_rotation(), Vec3(1, 2, 3));
    Box obb_r = fit_box(r.V, {}, BvType::Obb);
    expect_contains_all(obb_r, r.V);
    EXPECT_NEAR(obb_r.volume(), obb.volume(), 1e-6 * obb.volume());
  }
}

// The box's surface at any even face count from 12: closed and outward (every directed edge once,
// its reverse once), the box's volume, every vertex on its surface.
TEST(BoundingVolume, ALongBoxsMeshIsNoThinnerThanItsSides) {
  // A needle's box, 200 times as long as it is thick: its sides are strips one cell high, and
  // its triangles' smallest angle is a cell's (3.4 degrees at 100 faces, 12 cells along; splits
  // at the largest triangles' centroids gave 0.02).
  Box box;
  box.half = Vec3(1, 0.005, 0.005);
  for (int faces : {12, 100, 102, 1000}) {
    const Mesh m = box_mesh(box, faces);
    EXPECT_EQ(static_cast<int>(m.F.size()), faces) << faces;
    EXPECT_NEAR(signed_volume(m), box.volume(), 1e-9 * box.volume()) << faces;
    // A strip of cells one high: (faces - 4) / 8 of them along the length.
    const double cell = 2.0 / ((faces - 4) / 8);
    EXPECT_GE(mesh_min_angle(m), (1 - 1e-9) * std::atan(0.01 / cell)) << faces;
  }
}

TEST(BoundingVolume, AnEnclosingPolyhedronHoldsTheBoxWithTheFacesAskedFor) {
  // 4, 6, 8 and 10 faces about a turned, long box: closed, every edge once each way, outward,
  // and every corner of the box strictly inside every face's plane.
  Box box;
  box.center = Vec3(1, -2, 0.5);
  box.axes = some_rotation();
  box.half = Vec3(3, 0.5, 1.5);
  for (int faces : {4, 6, 8, 10}) {
    const Mesh m = enclosing_polyhedron(box, faces);
    EXPECT_EQ(static_cast<int>(m.F.size()), faces);
    test::expect_edges_paired(m);
    EXPECT_GT(signed_volume(m), box.volume()) << faces;
    for (const Tri& t : m.F) {
      const Vec3 n = (m.V[t[1]] - m.V[t[0]]).cross(m.V[t[2]] - m.V[t[0]]).normalized();
      for (const Vec3& corner : box.corners()) {
        EXPECT_LT(n.dot(corner - m.V[t[0]]), -0.01) << faces;
      }
    }
  }
}

TEST(BoundingVolume, BoxMeshIsTheBoxWithTheFacesAskedFor) {
  Box box;
  box.center = Vec3(1, -2, 0.5);
  box.axes = some_rotation();
  box.half = Vec3(3, 0.5, 1.5);
  for (int faces : {12, 14, 20, 101, 300}) {
    const Mesh m = box_mesh(box, faces);
    EXPECT_EQ(static_cast<int>(m.F.size()), faces - faces % 2);
    test::expect_edges_paired(m);
    EXPECT_NEAR(signed_volume(m), box.volume(), 1e-9 * box.volume());
    // From 100 faces on the cells are near squares: right triangles of 36.9 degrees or more
    // (splits at the largest triangles' centroids gave 1.7 degrees at 100 faces, 0.6 at 300).
    if (faces >= 100) {
      EXPECT_GT(mesh_min_angle(m) * 180 / M_PI, 35.0) << faces;
    }
    for (const Vec3& p : m.V) {
      const Vec3 local = box.axes.transpose() * (p - box.center);
      EXPECT_NEAR((local.cwiseAbs().array() / box.half.array()).maxCoeff(), 1.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace autocage
