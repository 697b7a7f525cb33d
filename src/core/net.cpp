// Stage 4: the triangular net (Kanaya et al. 2.3). The hull is split 1:4 at edge midpoints, which
// keeps it exactly, then remeshed in the manner of Botsch and Kobbelt's isotropic remeshing:
// rounds of (split edges longer than 4/3 L, collapse edges shorter than 4/5 L, flip edges toward
// valence 6 or a larger minimum angle, tangential smoothing), with L the target edge length.
//
// Vertices never leave the hull's surface. Hull edges whose dihedral angle exceeds kFeatureDeg are
// features; they group into chains that end at corner vertices (a hull vertex with other than two
// feature edges, or whose two feature edges are not collinear). Hull faces joined across
// non-feature edges form smooth regions. Each net vertex is tagged: a corner (fixed), on a chain
// (moves along it), or in a region (moves on that region's faces). A net triangle's three vertices
// always share a region, so no triangle spans a crease, and feature edges are never flipped nor
// collapsed across. Collapses move a vertex onto its neighbour, so they need no projection; splits
// and smoothing project back onto the chain or region (closest point, brute force over the hull's
// few faces with plane-distance culling).
#include "core/net.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>

#include "core/edge_table.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/union_find.h"

namespace autocage {

namespace {

constexpr double kFeatureDeg = 20.0;
constexpr int kMaxLevels = 8;          // subdivision levels at most
constexpr size_t kMaxFaces = 4 << 20;  // subdivision stops before exceeding this many faces

double deg(double rad) { return rad * 180.0 / M_PI; }

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

// The hull's features, chains and smooth regions, and projections onto them.
struct HullSurface {
  const Mesh& hull;
  double tol = 0;                // "on" the hull: 1e-9 of its diagonal
  std::vector<Vec3> normals;     // per hull face
  std::vector<int> face_region;  // per hull face
  std::vector<std::vector<int>> region_faces;
  std::vector<std::array<int, 2>> segments;  // feature edges
  std::vector<int> segment_chain;
  std::vector<std::vector<int>> chain_segments;
  std::vector<std::vector<int>> chain_regions;   // the regions on either side (1 or 2)
  std::vector<char> corner;                      // per hull vertex
  std::vector<std::vector<int>> vertex_regions;  // per hull vertex, sorted
  std::vector<std::vector<int>> vertex_chains;   // per hull vertex, sorted

  explicit HullSurface(const Mesh& h) : hull(h) {
    const int nf = static_cast<int>(h.F.size()), nv = static_cast<int>(h.V.size());
    tol = 1e-9 * bounding_box(h.V).diagonal();
    for (int f = 0; f < nf; ++f) normals.push_back(face_normal(h, f));
    const EdgeTable edges = edge_table(h);
    const double cos_feature = std::cos(kFeatureDeg * M_PI / 180.0);
    UnionFind region(nf);
    std::vector<std::vector<int>> vertex_segments(nv);
    std::vector<std::array<int, 2>> segment_faces;  // the faces on either side of a feature edge
    for (int e = 0; e < edges.size(); ++e) {
      if (edges.uses(e) != 2) throw Error("net: the hull is not closed and manifold");
      const int f0 = EdgeTable::face(edges.use[edges.first[e]]);
      const int f1 = EdgeTable::face(edges.use[edges.first[e] + 1]);
      const auto [a, b] = edges.edges[e];
      if (normals[f0].dot(normals[f1]) < cos_feature) {
        vertex_segments[a].push_back(static_cast<int>(segments.size()));
        vertex_segments[b].push_back(static_cast<int>(segments.size()));
        segments.push_back({a, b});
        segment_faces.push_back({f0, f1});
      } else {
        region.unite(f0, f1);
      }
    }
    std::map<int, int> region_id;
    for (int f = 0; f < nf; ++f) {
      auto it = region_id.emplace(region.find(f), static_cast<int>(region_id.size())).first;
      face_region.push_back(it->second);
    }
    region_faces.resize(region_id.size());
    for (int f = 0; f < nf; ++f) region_faces[face_region[f]].push_back(f);

    corner.assign(nv, 0);
    for (int v = 0; v < nv; ++v) {
      const auto& s = vertex_segments[v];
      if (s.empty()) continue;
      if (s.size() != 2) {
        corner[v] = 1;
        continue;
      }
      auto other = [&](int seg) {
        return segments[seg][0] == v ? segments[seg][1] : segments[seg][0];
      };
      // Only a straight joint is not a corner: a chain is then one straight line, and an edge
      // between two of its vertices runs along it exactly when its midpoint is on it.
      Vec3 in = (h.V[v] - h.V[other(s[0])]).normalized();
      Vec3 out = (h.V[other(s[1])] - h.V[v]).normalized();
      corner[v] = in.dot(out) < 1 - 1e-10;
    }
    // Chains: feature edges joined at non-corner vertices.
    const int ns = static_cast<int>(segments.size());
    UnionFind chain(ns);
    for (int v = 0; v < nv; ++v) {
      if (!corner[v] && vertex_segments[v].size() == 2) {
        chain.unite(vertex_segments[v][0], vertex_segments[v][1]);
      }
    }
    std::map<int, int> chain_id;
    for (int s = 0; s < ns; ++s) {
      auto it = chain_id.emplace(chain.find(s), static_cast<int>(chain_id.size())).first;
      segment_chain.push_back(it->second);
    }
    chain_segments.resize(chain_id.size());
    chain_regions.resize(chain_id.size());
    for (int s = 0; s < ns; ++s) {
      const int c = segment_chain[s];
      chain_segments[c].push_back(s);
      if (chain_regions[c].empty()) {
        for (int f : segment_faces[s]) chain_regions[c].push_back(face_region[f]);
        std::sort(chain_regions[c].begin(), chain_regions[c].end());
        chain_regions[c].erase(std::unique(chain_regions[c].begin(), chain_regions[c].end()),
                               chain_regions[c].end());
      }
    }
    vertex_regions.resize(nv);
    vertex_chains.resize(nv);
    for (int f = 0; f < nf; ++f) {
      for (int v : h.F[f]) vertex_regions[v].push_back(face_region[f]);
    }
    for (int v = 0; v < nv; ++v) {
      for (int s : vertex_segments[v]) vertex_chains[v].push_back(segment_chain[s]);
      for (auto* list : {&vertex_regions[v], &vertex_chains[v]}) {
        std::sort(list->begin(), list->end());
        list->erase(std::unique(list->begin(), list->end()), list->end());
      }
    }
  }

  Vec3 project_to_region(const Vec3& p, int region, int* face = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    Vec3 q = p;
    for (int f : region_faces[region]) {
      const Tri& t = hull.F[f];
      const double plane = normals[f].dot(p - hull.V[t[0]]);
      if (plane * plane >= best) continue;
      Vec3 c = closest_point_on_triangle(p, hull.V[t[0]], hull.V[t[1]], hull.V[t[2]]);
      double d = (c - p).squaredNorm();
      if (d < best) {
        best = d, q = c;
        if (face) *face = f;
      }
    }
    return q;
  }

  Vec3 project_to_chain(const Vec3& p, int chain, Vec3* tangent = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    Vec3 q = p;
    for (int s : chain_segments[chain]) {
      const Vec3& a = hull.V[segments[s][0]];
      const Vec3& b = hull.V[segments[s][1]];
      Vec3 c = closest_on_segment(p, a, b);
      double d = (c - p).squaredNorm();
      if (d < best) {
        best = d, q = c;
        if (tangent) *tangent = (b - a).normalized();
      }
    }
    return q;
  }

  double distance_to_chain(const Vec3& p, int chain) const {
    return (project_to_chain(p, chain) - p).norm();
  }
};

enum class Kind { Corner, Chain, Region };
struct Tag {
  Kind kind = Kind::Region;
  int id = 0;  // hull vertex, chain or region
};

Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); }

// When flips may be made. Valence: toward valence 6 without losing much angle, or a larger
// minimum angle. Angle: a larger minimum angle (Delaunay-like). Rescue: a triangle under
// 20 degrees may be fixed even across a feature or a region boundary; this is for hull slivers
// between two creases, whose tip angle no feature-keeping triangulation can avoid. Both new
// triangles still have their vertices on the hull, so the net stays on and inside it.
enum class FlipRule { Valence, Angle, Rescue };
constexpr double kRescueRad = 20.0 * M_PI / 180.0;

// The net under remeshing: faces and vertices are marked dead rather than erased.
class Remesher {
 public:
  Remesher(const HullSurface& surface, Mesh mesh, double target)
      : S_(surface), V_(std::move(mesh.V)), F_(std::move(mesh.F)), L_(target) {
    face_alive_.assign(F_.size(), 1);
    vertex_alive_.assign(V_.size(), 1);
    live_vertices_ = static_cast<int>(V_.size());
    vf_.resize(V_.size());
    for (int f = 0; f < static_cast<int>(F_.size()); ++f) {
      for (int v : F_[f]) vf_[v].push_back(f);
    }
    for (const Vec3& p : V_) tags_.push_back(classify(p));
  }

  int split_long_edges() {
    int n = 0;
    for (const auto& [a, b] : live_edges()) {
      if (!vertex_alive_[a] || !vertex_alive_[b]) continue;
      if ((V_[a] - V_[b]).norm() > 4.0 / 3.0 * L_ && split(a, b)) ++n;
    }
    return n;
  }

  // relaxed: only edges shorter than L / 2, and a vertex on a chain may leave it (see collapse).
  int collapse_short_edges(bool relaxed) {
    const double limit = (relaxed ? 0.5 : 0.8) * L_;
    int n = 0;
    auto edges = live_edges();
    std::sort(edges.begin(), edges.end(), [&](const auto& e, const auto& g) {
      return (V_[e[0]] - V_[e[1]]).squaredNorm() < (V_[g[0]] - V_[g[1]]).squaredNorm();
    });
    for (const auto& [a, b] : edges) {
      if (!vertex_alive_[a] || !vertex_alive_[b]) continue;
      if ((V_[a] - V_[b]).norm() >= limit) continue;
      if (collapse(a, b, relaxed) || collapse(b, a, relaxed)) ++n;
    }
    return n;
  }

  int flip_edges(FlipRule rule) {
    int n = 0;
    for (const auto& [a, b] : live_edges()) {
      if (flip(a, b, rule)) ++n;
    }
    return n;
  }

  double smooth(double lambda) {
    double max_move = 0;
    for (int v = 0; v < static_cast<int>(V_.size()); ++v) {
      if (!vertex_alive_[v] || tags_[v].kind == Kind::Corner) continue;
      const std::vector<int> nb = neighbours(v);
      if (nb.empty()) continue;
      Vec3 centroid = Vec3::Zero();
      for (int u : nb) centroid += V_[u];
      centroid /= static_cast<double>(nb.size());
      Vec3 normal = Vec3::Zero();
      for (int f : vf_[v]) normal += triangle_normal(V_[F_[f][0]], V_[F_[f][1]], V_[F_[f][2]]);
      normal.normalize();
      Vec3 d = centroid - V_[v];
      Vec3 p;
      if (tags_[v].kind == Kind::Chain) {
        // Along the chain, toward the middle of the two neighbours on it: even spacing.
        std::vector<int> along;
        for (int u : nb) {
          if (feature_chain(v, u) == tags_[v].id) along.push_back(u);
        }
        if (along.size() != 2) continue;
        d = 0.5 * (V_[along[0]] + V_[along[1]]) - V_[v];
        Vec3 t = Vec3::Zero();
        S_.project_to_chain(V_[v], tags_[v].id, &t);
        p = S_.project_to_chain(V_[v] + lambda * d.dot(t) * t, tags_[v].id);
      } else {
        d -= d.dot(normal) * normal;
        p = S_.project_to_region(V_[v] + lambda * d, tags_[v].id);
      }
      if (!move_keeps_faces(v, p)) continue;
      max_move = std::max(max_move, (p - V_[v]).norm());
      V_[v] = p;
    }
    return max_move;
  }

  double min_angle_deg() const {
    double m = M_PI;
    for (int f = 0; f < static_cast<int>(F_.size()); ++f) {
      if (face_alive_[f])
        m = std::min(m, triangle_min_angle(V_[F_[f][0]], V_[F_[f][1]], V_[F_[f][2]]));
    }
    return deg(m);
  }

  Mesh result() const { return live_mesh(V_, F_, face_alive_); }

 private:
  Tag classify(const Vec3& p) const {
    const Mesh& h = S_.hull;
    for (int v = 0; v < static_cast<int>(h.V.size()); ++v) {
      if (S_.corner[v] && (h.V[v] - p).norm() <= S_.tol) return {Kind::Corner, v};
    }
    for (int c = 0; c < static_cast<int>(S_.chain_segments.size()); ++c) {
      if (S_.distance_to_chain(p, c) <= S_.tol) return {Kind::Chain, c};
    }
    double best = std::numeric_limits<double>::infinity();
    int region = 0;
    for (int f = 0; f < static_cast<int>(h.F.size()); ++f) {
      const Tri& t = h.F[f];
      double d = (closest_point_on_triangle(p, h.V[t[0]], h.V[t[1]], h.V[t[2]]) - p).squaredNorm();
      if (d < best) best = d, region = S_.face_region[f];
    }
    return {Kind::Region, region};
  }

  std::vector<int> regions(int v) const {
    switch (tags_[v].kind) {
      case Kind::Corner:
        return S_.vertex_regions[tags_[v].id];
      case Kind::Chain:
        return S_.chain_regions[tags_[v].id];
      case Kind::Region:
        break;
    }
    return {tags_[v].id};
  }

  // The regions the three vertices all touch: a triangle needs one.
  bool shares_region(int a, int b, int c) const {
    std::vector<int> ra = regions(a), rb = regions(b), rc = regions(c);
    for (int r : ra) {
      if (std::find(rb.begin(), rb.end(), r) != rb.end() &&
          std::find(rc.begin(), rc.end(), r) != rc.end()) {
        return true;
      }
    }
    return false;
  }

  std::vector<int> chains(int v) const {
    if (tags_[v].kind == Kind::Corner) return S_.vertex_chains[tags_[v].id];
    if (tags_[v].kind == Kind::Chain) return {tags_[v].id};
    return {};
  }

  // The chain the edge runs along, or -1.
  int feature_chain(int a, int b) const {
    const Vec3 mid = 0.5 * (V_[a] + V_[b]);
    for (int c : chains(a)) {
      const auto cb = chains(b);
      if (std::find(cb.begin(), cb.end(), c) != cb.end() &&
          S_.distance_to_chain(mid, c) <= S_.tol + 1e-5 * (V_[a] - V_[b]).norm()) {
        return c;
      }
    }
    return -1;
  }

  std::vector<std::array<int, 2>> live_edges() const {
    std::vector<Tri> live;
    for (int f = 0; f < static_cast<int>(F_.size()); ++f) {
      if (face_alive_[f]) live.push_back(F_[f]);
    }
    return edge_table(live, static_cast<int>(V_.size())).edges;
  }

  std::vector<int> neighbours(int v) const {
    std::vector<int> nb;
    for (int f : vf_[v]) {
      for (int u : F_[f]) {
        if (u != v) nb.push_back(u);
      }
    }
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    return nb;
  }

  // Faces containing both a and b.
  std::vector<int> edge_faces(int a, int b) const {
    std::vector<int> fs;
    for (int f : vf_[a]) {
      if (std::find(F_[f].begin(), F_[f].end(), b) != F_[f].end()) fs.push_back(f);
    }
    return fs;
  }

  // Face f rotated so that it reads (a, b, c) with a -> b one of its edges; returns c.
  int opposite(int f, int a, int b) const {
    for (int k = 0; k < 3; ++k) {
      if (F_[f][k] == a && F_[f][(k + 1) % 3] == b) return F_[f][(k + 2) % 3];
    }
    return -1;
  }

  int add_face(const Tri& t) {
    const int f = static_cast<int>(F_.size());
    F_.push_back(t);
    face_alive_.push_back(1);
    for (int v : t) vf_[v].push_back(f);
    return f;
  }

  void remove_face_from(int v, int f) {
    auto& l = vf_[v];
    l.erase(std::remove(l.begin(), l.end(), f), l.end());
  }

  bool split(int a, int b) {
    const std::vector<int> fs = edge_faces(a, b);
    if (fs.size() != 2) return false;
    const int chain = feature_chain(a, b);
    const Vec3 mid = 0.5 * (V_[a] + V_[b]);
    Tag tag;
    Vec3 p;
    if (chain >= 0) {
      tag = {Kind::Chain, chain};
      p = S_.project_to_chain(mid, chain);
    } else {
      // A region shared by a, b and both opposite vertices exists: both faces have one.
      int region = -1;
      for (int r : regions(a)) {
        const auto& rb = regions(b);
        if (std::find(rb.begin(), rb.end(), r) == rb.end()) continue;
        bool all = true;
        for (int f : fs) {
          int c = F_[f][0] + F_[f][1] + F_[f][2] - a - b;
          const auto& rc = regions(c);
          all = all && std::find(rc.begin(), rc.end(), r) != rc.end();
        }
        if (all) {
          region = r;
          break;
        }
      }
      if (region < 0) return false;
      tag = {Kind::Region, region};
      p = S_.project_to_region(mid, region);
    }
    const int m = static_cast<int>(V_.size());
    V_.push_back(p);
    vertex_alive_.push_back(1);
    ++live_vertices_;
    tags_.push_back(tag);
    vf_.emplace_back();
    for (int f : fs) {
      int u = a, w = b;
      int c = opposite(f, u, w);
      if (c < 0) std::swap(u, w), c = opposite(f, u, w);
      assert(c >= 0);
      // (u, w, c) becomes (u, m, c) and (m, w, c).
      for (int k = 0; k < 3; ++k) {
        if (F_[f][k] == w) F_[f][k] = m;
      }
      remove_face_from(w, f);
      vf_[m].push_back(f);
      add_face({m, w, c});
    }
    ++splits_;
    return true;
  }

  // Would moving v to p keep every face around v facing the same way and non-degenerate?
  bool move_keeps_faces(int v, const Vec3& p, int skip_with = -1) const {
    for (int f : vf_[v]) {
      const Tri& t = F_[f];
      if (skip_with >= 0 && std::find(t.begin(), t.end(), skip_with) != t.end()) continue;
      Vec3 q[3];
      for (int k = 0; k < 3; ++k) q[k] = t[k] == v ? p : V_[t[k]];
      Vec3 before = triangle_normal(V_[t[0]], V_[t[1]], V_[t[2]]);
      Vec3 after = triangle_normal(q[0], q[1], q[2]);
      if (after.norm() <= 1e-12 * L_ * L_) return false;
      if (after.dot(before) <= 0.1 * after.norm() * before.norm()) return false;
      if (triangle_min_angle(q[0], q[1], q[2]) < 1e-3) return false;
    }
    return true;
  }

  // Moves a onto b, removing a and the two faces of edge (a, b). Relaxed, a vertex on a chain
  // may collapse across it and new triangles may span regions: where two chains run closer than
  // L / 2 (an acute corner, a narrow bevel of the hull) the feature cannot be kept with
  // well-shaped triangles. b is on the hull's surface, so the net still is.
  bool collapse(int a, int b, bool relaxed) {
    const Tag& ta = tags_[a];
    // Relaxed, a corner closer than L / 2 to another corner or a chain may go: the hull has
    // detail finer than the net can carry there.
    if (ta.kind == Kind::Corner && (!relaxed || tags_[b].kind == Kind::Region)) return false;
    if (ta.kind == Kind::Chain && feature_chain(a, b) < 0) {
      // Relaxed, only onto another chain or a corner: a region vertex would rather go onto a.
      if (!relaxed || tags_[b].kind == Kind::Region) return false;
    }
    const std::vector<int> fs = edge_faces(a, b);
    if (fs.size() != 2) return false;
    const int c = F_[fs[0]][0] + F_[fs[0]][1] + F_[fs[0]][2] - a - b;
    const int d = F_[fs[1]][0] + F_[fs[1]][1] + F_[fs[1]][2] - a - b;
    const std::vector<int> na = neighbours(a), nb = neighbours(b);
    std::vector<int> common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != 2) return false;  // link condition
    if (neighbours(c).size() <= 3 || neighbours(d).size() <= 3) return false;
    if (live_vertices_ <= 4) return false;
    const double longest = (relaxed ? 1.6 : 4.0 / 3.0) * L_;
    for (int u : na) {
      if ((V_[u] - V_[b]).norm() > longest) return false;
    }
    if (!move_keeps_faces(a, V_[b], b)) return false;
    for (int f : vf_[a]) {
      const Tri& t = F_[f];
      if (std::find(t.begin(), t.end(), b) != t.end()) continue;
      int x = t[0] == a ? t[1] : t[0], y = t[2] == a ? t[1] : t[2];
      if (!relaxed && !shares_region(b, x, y)) return false;
    }
    for (int f : fs) {
      face_alive_[f] = 0;
      for (int v : F_[f]) remove_face_from(v, f);
    }
    for (int f : vf_[a]) {
      for (int k = 0; k < 3; ++k) {
        if (F_[f][k] == a) F_[f][k] = b;
      }
      vf_[b].push_back(f);
    }
    vf_[a].clear();
    vertex_alive_[a] = 0;
    --live_vertices_;
    ++collapses_;
    return true;
  }

  bool flip(int a, int b, FlipRule rule) {
    if (!vertex_alive_[a] || !vertex_alive_[b]) return false;
    std::vector<int> fs = edge_faces(a, b);
    if (fs.size() != 2) return false;
    if (opposite(fs[0], a, b) < 0) std::swap(fs[0], fs[1]);
    const int c = opposite(fs[0], a, b);  // (a, b, c)
    const int d = opposite(fs[1], b, a);  // (b, a, d)
    if (c < 0 || d < 0 || c == d) return false;
    const bool rescue = rule == FlipRule::Rescue;
    if (!rescue && feature_chain(a, b) >= 0) return false;
    const std::vector<int> nc = neighbours(c);
    if (std::binary_search(nc.begin(), nc.end(), d)) return false;
    const int va = static_cast<int>(neighbours(a).size()),
              vb = static_cast<int>(neighbours(b).size());
    const int vc = static_cast<int>(nc.size()), vd = static_cast<int>(neighbours(d).size());
    if (va <= 3 || vb <= 3) return false;
    const Vec3 &A = V_[a], &B = V_[b], &C = V_[c], &D = V_[d];
    const double before = std::min(triangle_min_angle(A, B, C), triangle_min_angle(B, A, D));
    const double after = std::min(triangle_min_angle(A, D, C), triangle_min_angle(D, B, C));
    auto dev = [](int x) { return std::abs(x - 6); };
    const int dev_before = dev(va) + dev(vb) + dev(vc) + dev(vd);
    const int dev_after = dev(va - 1) + dev(vb - 1) + dev(vc + 1) + dev(vd + 1);
    bool better = false;
    switch (rule) {
      case FlipRule::Valence:
        better = (after > before + 1e-3 && dev_after <= dev_before) ||
                 (dev_after < dev_before && after >= 0.75 * before);
        break;
      case FlipRule::Angle:
        better = after > before + 1e-3 && dev_after <= dev_before + 2;
        break;
      case FlipRule::Rescue:
        better = before < kRescueRad && after > before + 1e-3;
        break;
    }
    if (!better) return false;
    const Vec3 n1 = triangle_normal(A, B, C), n2 = triangle_normal(B, A, D);
    const Vec3 m1 = triangle_normal(A, D, C), m2 = triangle_normal(D, B, C);
    for (const Vec3& m : {m1, m2}) {
      if (m.norm() <= 1e-12 * L_ * L_) return false;
      for (const Vec3& n : {n1, n2}) {
        if (m.dot(n) <= 0.1 * m.norm() * n.norm()) return false;
      }
    }
    if (!rescue && (!shares_region(a, d, c) || !shares_region(d, b, c))) return false;
    // (a, b, c), (b, a, d) -> (a, d, c), (d, b, c).
    F_[fs[0]] = {a, d, c};
    F_[fs[1]] = {d, b, c};
    remove_face_from(b, fs[0]);
    remove_face_from(a, fs[1]);
    vf_[d].push_back(fs[0]);
    vf_[c].push_back(fs[1]);
    ++flips_;
    return true;
  }

  const HullSurface& S_;
  std::vector<Vec3> V_;
  std::vector<Tri> F_;
  double L_;
  std::vector<char> face_alive_, vertex_alive_;
  int live_vertices_ = 0;
  std::vector<Tag> tags_;
  std::vector<std::vector<int>> vf_;

 public:
  int splits_ = 0, collapses_ = 0, flips_ = 0;
};

double longest_edge(const Mesh& mesh) {
  double m = 0;
  for (const Tri& t : mesh.F) {
    for (int k = 0; k < 3; ++k) m = std::max(m, (mesh.V[t[k]] - mesh.V[t[(k + 1) % 3]]).norm());
  }
  return m;
}

}  // namespace

Mesh build_net(const Mesh& hull, const NetOptions& options, double diagonal, NetStats* stats) {
  if (options.subdiv_levels < -1 || options.subdiv_levels > kMaxLevels) {
    throw OptionError("net subdivision levels " + std::to_string(options.subdiv_levels) +
                      ": allowed are -1 (automatic) to " + std::to_string(kMaxLevels));
  }
  if (!(options.target_edge > 0) || !std::isfinite(options.target_edge)) {
    throw OptionError("net target edge " + std::to_string(options.target_edge) +
                      ": must be a positive fraction of the diagonal");
  }
  if (options.remesh_iterations < 0) {
    throw OptionError("net remesh iterations " + std::to_string(options.remesh_iterations) +
                      ": must be 0 or more");
  }
  if (hull.empty()) throw Error("net: the hull is empty");
  const double target = options.target_edge * diagonal;
  NetStats st;
  Mesh net = hull;
  if (options.subdiv_levels >= 0) {
    for (; st.levels < options.subdiv_levels; ++st.levels) net = subdivide_midpoint(net);
  } else {
    while (st.levels < kMaxLevels && longest_edge(net) > target && net.F.size() * 4 <= kMaxFaces) {
      net = subdivide_midpoint(net);
      ++st.levels;
    }
  }
  if (options.remesh && options.remesh_iterations > 0) {
    HullSurface surface(hull);
    Remesher r(surface, std::move(net), target);
    for (int i = 0; i < options.remesh_iterations; ++i) {
      for (int k = 0; k < 4 && r.split_long_edges() > 0; ++k) {
      }
      r.collapse_short_edges(false);
      if (2 * i >= options.remesh_iterations) r.collapse_short_edges(true);
      r.flip_edges(FlipRule::Valence);
      for (int k = 0; k < 3; ++k) r.smooth(0.5);
    }
    for (int k = 0; k < 5 && r.flip_edges(FlipRule::Angle) > 0; ++k) {
    }
    for (int k = 0; k < 3; ++k) {
      int changed = r.flip_edges(FlipRule::Rescue) + r.collapse_short_edges(true);
      r.smooth(0.5);
      r.flip_edges(FlipRule::Angle);
      if (changed == 0) break;
    }
    st.remesh_splits = r.splits_;
    st.remesh_collapses = r.collapses_;
    st.remesh_flips = r.flips_;
    net = r.result();
  }
  st.min_angle_deg = deg(mesh_min_angle(net));
  if (stats) *stats = st;
  return net;
}

Mesh build_clear_net(const Mesh& hull, const NetOptions& options, double diagonal,
                     const TriangleBvh& model, double clearance, NetStats* stats, bool* remeshed) {
  Mesh net = build_net(hull, options, diagonal, stats);
  bool clear = true;
  for (const Tri& t : net.F) {
    if (model.triangle_within(net.V[t[0]], net.V[t[1]], net.V[t[2]], clearance)) {
      clear = false;
      break;
    }
  }
  if (remeshed) *remeshed = clear && options.remesh;
  if (clear) return net;
  NetOptions plain = options;
  plain.remesh = false;
  const double target_faces = std::max<double>(net.F.size(), 2.0 * hull.F.size());
  int levels = 0;
  while (levels < 6 && hull.F.size() * std::pow(4.0, levels + 1) <= target_faces) ++levels;
  if (plain.subdiv_levels < 0 || plain.subdiv_levels > levels) plain.subdiv_levels = levels;
  return build_net(hull, plain, diagonal, stats);
}

}  // namespace autocage
