// Stage 1: the bounding volume. An AABB is the coordinate-wise min and max. An OBB follows
// principal component analysis: the eigenvectors of the points' covariance give the axes (sorted
// by decreasing variance, made right-handed, signs fixed so the largest component of each axis is
// positive for determinism); the extents are the ranges of the projections, so the box centre is
// the middle of those ranges, not the mean. A degenerate covariance still has an orthonormal
// eigenbasis, so one point, collinear or coplanar points give zero extents, never NaN.
#include "core/bounding_volume.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/convex_hull.h"

namespace autocage {

std::array<Vec3, 8> Box::corners() const {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Vec3 t((i & 1) ? half[0] : -half[0], (i & 2) ? half[1] : -half[1],
                 (i & 4) ? half[2] : -half[2]);
    c[i] = center + axes * t;
  }
  return c;
}

bool Box::contains(const Vec3& p, double eps) const {
  Vec3 local = axes.transpose() * (p - center);
  return (local.cwiseAbs().array() <= half.array() + eps).all();
}

Box Box::inflated(double margin) const {
  Box b = *this;
  b.half = (half.array() + margin).cwiseMax(0.0);
  return b;
}

Mesh box_mesh(const Box& box, int faces) {
  const std::array<Vec3, 8> c = box.corners();
  Mesh m = convex_hull(std::vector<Vec3>(c.begin(), c.end()));  // two triangles a side
  std::priority_queue<std::pair<double, int>> largest;
  for (int f = 0; f < static_cast<int>(m.F.size()); ++f) largest.push({face_area(m, f), f});
  while (static_cast<int>(m.F.size()) + 2 <= faces) {
    const int f = largest.top().second;
    largest.pop();
    const Tri t = m.F[f];
    const int g = static_cast<int>(m.V.size());
    m.V.push_back((m.V[t[0]] + m.V[t[1]] + m.V[t[2]]) / 3);
    m.F[f] = {t[0], t[1], g};
    m.F.push_back({t[1], t[2], g});
    m.F.push_back({t[2], t[0], g});
    for (int n : {f, static_cast<int>(m.F.size()) - 2, static_cast<int>(m.F.size()) - 1}) {
      largest.push({face_area(m, n), n});
    }
  }
  return m;
}

namespace {

template <typename Visit>
void for_each_point(const std::vector<Vec3>& points, const std::vector<int>& subset, Visit visit) {
  if (subset.empty()) {
    for (const Vec3& p : points) visit(p);
  } else {
    for (int i : subset) visit(points[i]);
  }
}

// The principal axes of the points as a rotation, columns by decreasing variance.
Mat3 principal_axes(const std::vector<Vec3>& points, const std::vector<int>& subset) {
  Vec3 mean = Vec3::Zero();
  size_t n = 0;
  for_each_point(points, subset, [&](const Vec3& p) {
    mean += p;
    ++n;
  });
  mean /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for_each_point(points, subset, [&](const Vec3& p) {
    Vec3 d = p - mean;
    cov.noalias() += d * d.transpose();
  });
  cov /= static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Mat3> solver(cov);
  Mat3 axes = Mat3::Identity();
  if (solver.info() == Eigen::Success && solver.eigenvectors().allFinite()) {
    // Eigen sorts eigenvalues increasingly.
    for (int k = 0; k < 3; ++k) axes.col(k) = solver.eigenvectors().col(2 - k);
  }
  for (int k = 0; k < 2; ++k) {
    Eigen::Index big;
    axes.col(k).cwiseAbs().maxCoeff(&big);
    if (axes(big, k) < 0) axes.col(k) = -axes.col(k);
    axes.col(k).normalize();
  }
  // Re-orthogonalise and close the frame right-handed.
  axes.col(1) = (axes.col(1) - axes.col(1).dot(axes.col(0)) * axes.col(0)).normalized();
  axes.col(2) = axes.col(0).cross(axes.col(1));
  return axes;
}

}  // namespace

Box fit_box(const std::vector<Vec3>& points, const std::vector<int>& subset, BvType type) {
  Box box;
  if (points.empty()) return box;
  if (type == BvType::Obb) box.axes = principal_axes(points, subset);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  const Mat3 at = box.axes.transpose();
  const bool aabb = type == BvType::Aabb;
  for_each_point(points, subset, [&](const Vec3& p) {
    Vec3 t = aabb ? p : Vec3(at * p);
    lo = lo.cwiseMin(t);
    hi = hi.cwiseMax(t);
  });
  box.half = 0.5 * (hi - lo);
  box.center = box.axes * (0.5 * (lo + hi));
  return box;
}

}  // namespace autocage
