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
#include <map>
#include <queue>
#include <tuple>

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

namespace {

// The box's surface on a lattice of n[a] cells along each axis a: every cell of a side split in
// two along the same diagonal, outward (the axes right-handed).
Mesh box_lattice(const Box& box, const std::array<int, 3>& n) {
  Mesh m;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](const std::array<int, 3>& k) {
    const auto [it, added] = index.emplace(k, static_cast<int>(m.V.size()));
    if (added) {
      Vec3 local;
      for (int a = 0; a < 3; ++a) local[a] = box.half[a] * (2.0 * k[a] / n[a] - 1);
      m.V.push_back(box.center + box.axes * local);
    }
    return it->second;
  };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;  // e_b x e_c = e_a
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n[b]; ++i) {
        for (int j = 0; j < n[c]; ++j) {
          std::array<int, 3> k00{}, k10{}, k11{}, k01{};
          for (auto* k : {&k00, &k10, &k11, &k01}) (*k)[a] = side ? n[a] : 0;
          k00[b] = k01[b] = i;
          k10[b] = k11[b] = i + 1;
          k00[c] = k10[c] = j;
          k01[c] = k11[c] = j + 1;
          const int v00 = vertex(k00), v10 = vertex(k10), v11 = vertex(k11), v01 = vertex(k01);
          if (side) {
            m.F.push_back({v00, v10, v11});
            m.F.push_back({v00, v11, v01});
          } else {
            m.F.push_back({v00, v11, v10});
            m.F.push_back({v00, v01, v11});
          }
        }
      }
    }
  }
  return m;
}

// Splits the longest edges of a closed mesh at their midpoints (each split: two faces more)
// until it has `faces` faces or more.
void split_longest_edges(Mesh& m, int faces) {
  std::map<std::pair<int, int>, int> face_of;  // directed edge -> its face
  for (int f = 0; f < static_cast<int>(m.F.size()); ++f) {
    for (int k = 0; k < 3; ++k) face_of[{m.F[f][k], m.F[f][(k + 1) % 3]}] = f;
  }
  std::priority_queue<std::tuple<double, int, int>> longest;
  auto push = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    longest.push({(m.V[a] - m.V[b]).squaredNorm(), a, b});
  };
  for (const auto& [edge, f] : face_of) {
    if (edge.first < edge.second) push(edge.first, edge.second);
  }
  while (static_cast<int>(m.F.size()) + 2 <= faces && !longest.empty()) {
    const auto [length, a, b] = longest.top();
    longest.pop();
    const auto ab = face_of.find({a, b}), ba = face_of.find({b, a});
    if (ab == face_of.end() || ba == face_of.end()) continue;  // split already
    const int mid = static_cast<int>(m.V.size());
    m.V.push_back(0.5 * (m.V[a] + m.V[b]));
    // Face (a, b, c) becomes (a, mid, c) and (mid, b, c); face (b, a, d) likewise.
    for (const auto& [from, to, f] : {std::tuple{a, b, ab->second}, std::tuple{b, a, ba->second}}) {
      const Tri t = m.F[f];
      int k = 0;
      while (t[k] != from) ++k;
      const int apex = t[(k + 2) % 3];
      const int g = static_cast<int>(m.F.size());
      m.F[f] = {from, mid, apex};
      m.F.push_back({mid, to, apex});
      face_of.erase({from, to});
      face_of[{from, mid}] = f;
      face_of[{mid, apex}] = f;
      face_of[{apex, from}] = f;
      face_of[{mid, to}] = g;
      face_of[{to, apex}] = g;
      face_of[{apex, mid}] = g;
      push(mid, apex);
    }
    push(a, mid);
    push(mid, b);
  }
}

}  // namespace

Mesh box_mesh(const Box& box, int faces) {
  // The lattice whose cells are nearest to squares among those of at most `faces` faces: cells
  // of about an edge h, n[a] = round(extent[a] / h) of them (at least one) along each axis; the
  // smallest h whose lattice has no more than `faces` faces, found by bisection.
  const Vec3 extent = 2 * box.half;
  auto lattice = [&](double h) {
    std::array<int, 3> n;
    for (int a = 0; a < 3; ++a) {
      n[a] = static_cast<int>(std::clamp(std::round(extent[a] / h), 1.0, 1e6));
    }
    return n;
  };
  auto count = [](const std::array<int, 3>& n) {
    return 4L * (static_cast<long>(n[0]) * n[1] + static_cast<long>(n[1]) * n[2] +
                 static_cast<long>(n[2]) * n[0]);
  };
  double lo = 0, hi = 2 * extent.maxCoeff() + 1e-300;  // hi: one cell along each axis
  for (int i = 0; i < 100 && lo < hi; ++i) {
    const double h = 0.5 * (lo + hi);
    if (h <= lo || h >= hi) break;
    (count(lattice(h)) <= faces ? hi : lo) = h;
  }
  Mesh m = box_lattice(box, lattice(hi));
  if (signed_volume(m) < 0) {
    for (Tri& t : m.F) std::swap(t[1], t[2]);  // a left-handed frame
  }
  split_longest_edges(m, faces);
  return m;
}

Mesh enclosing_polyhedron(const Box& box, int faces) {
  // About the cube [-1, 1]^3. The tetrahedron of corners (a, a, a), (a, -a, -a), ... holds it
  // for a >= 3 (its face planes are x + y + z = -a and the like). The bipyramid on an n-gon of
  // circumradius R and apexes at +-h: at height 1 its section is the n-gon halved (h = 2), whose
  // inradius R cos(pi / n) / 2 must reach the square's circumradius sqrt 2. Both are grown by 5 %
  // so that no corner of the cube lies on them.
  constexpr double kGrowth = 1.05;
  Mesh m;
  if (faces == 4) {
    const double a = 3 * kGrowth;
    m.V = {{a, a, a}, {a, -a, -a}, {-a, a, -a}, {-a, -a, a}};
    m.F = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  } else {
    const int n = faces / 2;
    const double h = 2 * kGrowth, r = kGrowth * 2 * std::sqrt(2.0) / std::cos(M_PI / n);
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;
      m.V.push_back({r * std::cos(t), r * std::sin(t), 0});
    }
    m.V.push_back({0, 0, h});
    m.V.push_back({0, 0, -h});
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      m.F.push_back({n, i, j});
      m.F.push_back({n + 1, j, i});
    }
  }
  for (Vec3& p : m.V) p = box.center + box.axes * box.half.cwiseProduct(p);
  if (signed_volume(m) < 0) {
    for (Tri& t : m.F) std::swap(t[1], t[2]);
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
