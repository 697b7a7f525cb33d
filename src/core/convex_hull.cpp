// Stage 3: the convex hull, by qhull (Barber, Dobkin and Huhdanpaa's Quickhull). Option "Qt"
// triangulates merged (coplanar) facets; qhull's default merging drops coplanar, interior and
// duplicate points, so only hull vertices are kept and re-indexed in qhull's vertex order. A facet
// lists its vertices in an order whose orientation is given by its toporient flag; swapping the
// first two when the flag is set makes every triangle counter-clockwise seen from outside.
// Flat input is caught before qhull with a farthest-point simplex test, so the message can say
// which dimension is missing; qhull's own messages are captured, never printed.
#include "core/convex_hull.h"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <cassert>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"

namespace autocage {

namespace {

std::string first_line(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  return line.empty() ? "unknown error" : line;
}

// Raises InputError unless the points span three dimensions (relative to their extent).
void check_not_flat(const std::vector<Vec3>& points) {
  const size_t n = points.size();
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw InputError("", "points are not finite: a coordinate is NaN or inf");
  }
  const double diag = bounding_box(points).diagonal();
  const double eps = 1e-10 * diag;
  auto fail = [&](const std::string& why) {
    throw InputError("", "points are flat: " + why + " (" + std::to_string(n) +
                             " points); a hull needs points spanning 3 dimensions");
  };
  if (n == 0) fail("there are none");
  if (!(diag > 0)) fail("they all coincide");
  auto farthest = [&](auto distance) {
    size_t best = 0;
    double best_d = -1;
    for (size_t i = 0; i < n; ++i) {
      double d = distance(points[i]);
      if (d > best_d) best_d = d, best = i;
    }
    return std::make_pair(best, best_d);
  };
  const Vec3 p0 = points[0];
  const Vec3 p1 = points[farthest([&](const Vec3& p) { return (p - p0).norm(); }).first];
  const Vec3 u = (p1 - p0).normalized();
  auto [i2, d2] = farthest([&](const Vec3& p) { return (p - p0 - (p - p0).dot(u) * u).norm(); });
  if (d2 <= eps) fail("they are collinear");
  const Vec3 w = u.cross(points[i2] - p0).normalized();
  auto [i3, d3] = farthest([&](const Vec3& p) { return std::abs((p - p0).dot(w)); });
  (void)i3;
  if (d3 <= eps) fail("they are coplanar");
}

}  // namespace

Mesh convex_hull(const std::vector<Vec3>& points) {
  check_not_flat(points);
  std::vector<double> xyz;
  xyz.reserve(points.size() * 3);
  for (const Vec3& p : points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});

  orgQhull::Qhull qh;
  std::ostringstream messages;
  qh.setErrorStream(&messages);
  qh.setOutputStream(&messages);
  try {
    qh.runQhull("", 3, static_cast<int>(points.size()), xyz.data(), "Qt");
  } catch (const orgQhull::QhullError& e) {
    const std::string what = first_line(e.what());
    if (e.errorCode() == 6154) throw InputError("", "points are flat: " + what);
    throw Error("convex hull: qhull failed: " + what);
  }

  Mesh hull;
  std::unordered_map<int, int> index;  // qhull vertex id -> hull vertex
  auto vertex = [&](const orgQhull::QhullVertex& v) {
    auto [it, added] = index.emplace(static_cast<int>(v.id()), static_cast<int>(hull.V.size()));
    if (added) {
      const double* c = v.point().coordinates();
      hull.V.emplace_back(c[0], c[1], c[2]);
    }
    return it->second;
  };
  for (const orgQhull::QhullFacet& f : qh.facetList()) {
    if (!f.isGood()) continue;
    orgQhull::QhullVertexSet vs = f.vertices();
    if (vs.size() != 3)
      throw Error("convex hull: qhull returned a facet with " + std::to_string(vs.size()) +
                  " vertices despite Qt");
    Tri t = {vertex(vs[0]), vertex(vs[1]), vertex(vs[2])};
    if (f.isTopOrient()) std::swap(t[1], t[2]);
    hull.F.push_back(t);
#ifndef NDEBUG
    const double* n = f.hyperplane().coordinates();
    Vec3 cross = (hull.V[t[1]] - hull.V[t[0]]).cross(hull.V[t[2]] - hull.V[t[0]]);
    assert(cross.dot(Vec3(n[0], n[1], n[2])) >= 0);
#endif
  }
  return hull;
}

Mesh leaf_hull(const BvTree& tree, double grow) {
  std::vector<Vec3> corners;
  corners.reserve(8 * tree.leaves.size());
  for (int leaf : tree.leaves) {
    for (const Vec3& c : tree.nodes[leaf].box.inflated(grow).corners()) corners.push_back(c);
  }
  return convex_hull(corners);
}

}  // namespace autocage
