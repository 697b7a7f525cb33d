// Branch and bound, all faces at once: pieces of faces wait in a queue by their bound (no point of
// the piece is further from the model: triangle_farthest_bound, geometry.h), the highest first, and
// the highest is split 1:4 until it is within the tolerance of the farthest point found; a piece is
// queued only if it could raise its own face's figure by more than the tolerance. Each centroid is
// searched no further than the bound of the piece it lies in, which lets the model's tree drop most
// of the model at once.
#include "core/far_faces.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "core/geometry.h"

namespace autocage {

namespace {

struct Piece {
  double bound;  // no point of the piece is further from the model
  int face;
  Vec3 a, b, c;
  bool operator<(const Piece& o) const { return bound < o.bound; }  // max-heap
};

// The most pieces split, per face of the cage: far more than any tolerance above the rounding
// needs, and a bound on the work for a degenerate model.
constexpr size_t kMostPiecesPerFace = 256;

}  // namespace

std::vector<FarFace> farthest_faces(const Mesh& cage, const TriangleBvh& model, double fraction,
                                    double tolerance) {
  const int n = static_cast<int>(cage.F.size());
  std::vector<FarFace> best(n);
  if (n == 0 || model.empty()) return {};
  std::vector<double> corner(cage.V.size());
#pragma omp parallel for schedule(static)
  for (long x = 0; x < static_cast<long>(cage.V.size()); ++x) {
    corner[x] = std::sqrt(model.closest_point(cage.V[x]).distance_sq);
  }
  double top = 0;  // the farthest point found on any face
  // The nearest model triangle to p, known to be at most `bound` away.
  auto nearest = [&](const Vec3& p, double bound) {
    TriangleBvh::Closest c;
    if (std::isfinite(bound)) {
      const double reach = bound * (1 + 1e-9) + tolerance;
      c = model.closest_point(p, reach * reach);
    }
    if (c.face < 0) c = model.closest_point(p);
    return c;
  };
  const Mesh& m = model.mesh();
  std::priority_queue<Piece> queue;
  auto offer = [&](int f, const Vec3& p, double d) {
    if (d > best[f].distance) best[f] = {f, d, p};
    top = std::max(top, d);
  };
  // A piece within a piece whose points are at most `bound` away (its centroid at most `reach`):
  // its centroid measured, and the piece queued if it may hold a farther point.
  auto add = [&](int f, const Vec3& a, const Vec3& b, const Vec3& c, double bound, double reach) {
    const Vec3 g = (a + b + c) / 3;
    const TriangleBvh::Closest near = nearest(g, reach);
    const double d = std::sqrt(near.distance_sq);
    offer(f, g, d);
    const Tri& t = m.F[near.face];
    const double ub =
        std::min(bound, triangle_farthest_bound(a, b, c, d, m.V[t[0]], m.V[t[1]], m.V[t[2]]));
    if (ub > best[f].distance + tolerance) queue.push({ub, f, a, b, c});
  };
  for (int f = 0; f < n; ++f) {
    const Tri& t = cage.F[f];
    best[f].face = f;
    for (int k = 0; k < 3; ++k) offer(f, cage.V[t[k]], corner[t[k]]);
    const Vec3 g = (cage.V[t[0]] + cage.V[t[1]] + cage.V[t[2]]) / 3;
    double reach = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) reach = std::min(reach, corner[t[k]] + (g - cage.V[t[k]]).norm());
    add(f, cage.V[t[0]], cage.V[t[1]], cage.V[t[2]], std::numeric_limits<double>::infinity(),
        reach);
  }
  const size_t most = kMostPiecesPerFace * static_cast<size_t>(n);
  size_t made = 0;
  while (!queue.empty()) {
    const Piece p = queue.top();
    queue.pop();
    if (p.bound <= top + tolerance) break;
    if (++made > most) break;
    const Vec3 ab = 0.5 * (p.a + p.b), bc = 0.5 * (p.b + p.c), ca = 0.5 * (p.c + p.a);
    add(p.face, p.a, ab, ca, p.bound, p.bound);
    add(p.face, ab, p.b, bc, p.bound, p.bound);
    add(p.face, ca, bc, p.c, p.bound, p.bound);
    add(p.face, ab, bc, ca, p.bound, p.bound);
  }
  std::vector<FarFace> out;
  for (const FarFace& f : best) {
    if (f.distance >= fraction * top) out.push_back(f);
  }
  std::sort(out.begin(), out.end(), [](const FarFace& x, const FarFace& y) {
    return x.distance != y.distance ? x.distance > y.distance : x.face < y.face;
  });
  return out;
}

}  // namespace autocage
