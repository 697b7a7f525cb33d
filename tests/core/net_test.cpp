#include "core/net.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "core/bv_tree.h"
#include "core/convex_hull.h"
#include "core/errors.h"
#include "test_meshes.h"

namespace autocage {
namespace {

double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Inside the prism: distance to the plane; otherwise to the nearest edge.
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - n.dot(p - a) * n;
  auto side = [&](const Vec3& u, const Vec3& v) { return (v - u).cross(q - u).dot(n) >= 0; };
  if (side(a, b) && side(b, c) && side(c, a)) return std::abs(n.dot(p - a));
  auto seg = [&](const Vec3& u, const Vec3& v) {
    double t = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (u + t * (v - u) - p).norm();
  };
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

double distance_to_mesh(const Vec3& p, const Mesh& m) {
  double d = std::numeric_limits<double>::infinity();
  for (const Tri& t : m.F)
    d = std::min(d, distance_to_triangle(p, m.V[t[0]], m.V[t[1]], m.V[t[2]]));
  return d;
}

// Closed, 2-manifold (each directed edge once, each vertex ring one fan), outward.
void expect_closed_manifold(const Mesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const Tri& t : m.F) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u);
  }
  // One fan per vertex: walk the ring through the "next" map.
  std::vector<std::map<int, int>> ring(m.V.size());
  for (const Tri& t : m.F) {
    for (int k = 0; k < 3; ++k) ring[t[k]][t[(k + 1) % 3]] = t[(k + 2) % 3];
  }
  for (size_t v = 0; v < m.V.size(); ++v) {
    ASSERT_GE(ring[v].size(), 3u) << v;
    int start = ring[v].begin()->first, u = start;
    size_t steps = 0;
    do {
      auto it = ring[v].find(u);
      ASSERT_NE(it, ring[v].end());
      u = it->second;
      ++steps;
    } while (u != start && steps <= ring[v].size());
    EXPECT_EQ(steps, ring[v].size()) << "vertex " << v << " is not one fan";
  }
  EXPECT_GT(signed_volume(m), 0);
}

void expect_valid_net(const Mesh& net, const Mesh& hull, double max_volume_loss) {
  expect_closed_manifold(net);
  const double diag = bounding_box(hull.V).diagonal();
  double worst = 0;
  for (const Vec3& p : net.V) worst = std::max(worst, distance_to_mesh(p, hull));
  EXPECT_LE(worst, 1e-9 * diag);
  const double vh = signed_volume(hull), vn = signed_volume(net);
  EXPECT_LE(vn, vh * (1 + 1e-9));
  EXPECT_GE(vn, vh * (1 - max_volume_loss));
}

// The hull the pipeline makes: leaf boxes grown by `margin`, their corners' hull.
Mesh leaf_hull(const Mesh& model, const char* plan, BvType type = BvType::Aabb, double margin = 0) {
  BvTree tree = build_bv_tree(model.V, {type}, {SplitPlan::parse(plan)});
  std::vector<Vec3> corners;
  for (int l : tree.leaves) {
    for (const Vec3& c : tree.nodes[l].box.inflated(margin).corners()) corners.push_back(c);
  }
  return convex_hull(corners);
}

TEST(Net, SubdivisionOnlyKeepsTheHullExactly) {
  Mesh hull = convex_hull(test::make_box(Vec3(0, 0, 0), Vec3(2, 1, 1)).V);
  NetOptions o;
  o.subdiv_levels = 2;
  o.remesh = false;
  NetStats st;
  Mesh net = build_net(hull, o, 1.0, &st);
  EXPECT_EQ(st.levels, 2);
  EXPECT_EQ(net.F.size(), hull.F.size() * 16);
  expect_valid_net(net, hull, 1e-12);
  EXPECT_NEAR(signed_volume(net), 2.0, 1e-12);
}

TEST(Net, AutomaticLevelsReachTheTargetLength) {
  Mesh hull = convex_hull(test::make_box(Vec3(0, 0, 0), Vec3(1, 1, 1)).V);
  NetOptions o;
  o.remesh = false;
  o.target_edge = 0.1;
  NetStats st;
  Mesh net = build_net(hull, o, 1.0, &st);
  EXPECT_EQ(st.levels, 4);  // sqrt(2) / 16 < 0.1 < sqrt(2) / 8
}

TEST(Net, RemeshedBoxIsValidKeepsCornersAndIsWellShaped) {
  Mesh hull = convex_hull(test::make_box(Vec3(0, 0, 0), Vec3(3, 1, 0.5)).V);
  const double diag = bounding_box(hull.V).diagonal();
  NetStats st;
  Mesh net = build_net(hull, NetOptions{}, diag, &st);
  expect_valid_net(net, hull, 1e-9);  // a box's edges are all features: no volume lost
  for (const Vec3& c : hull.V) {
    double d = std::numeric_limits<double>::infinity();
    for (const Vec3& p : net.V) d = std::min(d, (p - c).norm());
    EXPECT_LE(d, 1e-12) << "corner lost";
  }
  EXPECT_GT(st.min_angle_deg, 25);
  EXPECT_GT(st.remesh_collapses + st.remesh_splits, 0);
}

TEST(Net, RemeshedShapesAreValid) {
  struct Case {
    const char* name;
    Mesh hull;
  };
  std::vector<Case> cases = {
      {"sphere", convex_hull(test::make_uv_sphere(Vec3(1, 0, 0), 1.0, 10).V)},
      {"l-shape", convex_hull(test::make_l_shape().V)},
      {"torus leaves", leaf_hull(test::make_torus(2, 0.7, 48, 24), "y,y,x,x")},
      {"torus obb leaves", leaf_hull(test::make_torus(2, 0.7, 48, 24), "octree:1", BvType::Obb)},
      {"sphere leaves", leaf_hull(test::make_uv_sphere(Vec3(0, 0, 0), 1.0, 20), "longest:4")},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const double diag = bounding_box(c.hull.V).diagonal();
    NetStats st;
    Mesh net = build_net(c.hull, NetOptions{}, diag, &st);
    expect_valid_net(net, c.hull, 0.02);
    EXPECT_GT(st.min_angle_deg, 20);
    // Edges near the target: the mean within a factor 1.5.
    double sum = 0;
    auto edges = unique_edges(net);
    for (const auto& e : edges) sum += (net.V[e[0]] - net.V[e[1]]).norm();
    EXPECT_NEAR(sum / edges.size() / diag, 0.06, 0.03);
    std::printf("[ net ] %s: hull %zu faces -> net %zu faces, min angle %.1f deg, levels %d\n",
                c.name, c.hull.F.size(), net.F.size(), st.min_angle_deg, st.levels);
  }
}

TEST(Net, AssetsAtDefaultOptionsAreValidAndWellShaped) {
  for (const std::string& name : test::asset_names()) {
    SCOPED_TRACE(name);
    const Mesh model = test::read_asset(name);
    const double diag = bounding_box(model.V).diagonal();
    // As the pipeline does with the default clearance (0.005): leaves grown by 0.01 diag.
    const Mesh hull = leaf_hull(model, "y,y,x,x", BvType::Aabb, 0.01 * diag);
    NetStats st;
    Mesh net = build_net(hull, NetOptions{}, diag, &st);
    expect_valid_net(net, hull, 0.02);
    EXPECT_GT(st.min_angle_deg, 20);
    EXPECT_GT(net.F.size(), 500u);
    EXPECT_LT(net.F.size(), 4000u);
    std::printf("[ net ] %s: hull %zu faces -> net %zu faces, min angle %.1f deg, levels %d\n",
                name.c_str(), hull.F.size(), net.F.size(), st.min_angle_deg, st.levels);
  }
}

TEST(Net, AssetsWithFinerTreesAreValid) {
  for (const char* name : {"hand.off", "fandisk.off"}) {
    SCOPED_TRACE(name);
    const Mesh model = test::read_asset(name);
    const double diag = bounding_box(model.V).diagonal();
    const Mesh hull = leaf_hull(model, "octree:3", BvType::Obb, 0.01 * diag);
    NetStats st;
    Mesh net = build_net(hull, NetOptions{}, diag, &st);
    expect_valid_net(net, hull, 0.03);
    EXPECT_GT(st.min_angle_deg, 15);
  }
}

TEST(Net, RejectsBadOptions) {
  Mesh hull = convex_hull(test::make_box(Vec3(0, 0, 0), Vec3(1, 1, 1)).V);
  NetOptions o;
  o.target_edge = 0;
  EXPECT_THROW(build_net(hull, o, 1.0), OptionError);
  o = NetOptions{};
  o.subdiv_levels = -2;
  EXPECT_THROW(build_net(hull, o, 1.0), OptionError);
  o = NetOptions{};
  o.remesh_iterations = -1;
  EXPECT_THROW(build_net(hull, o, 1.0), OptionError);
}

}  // namespace
}  // namespace autocage
