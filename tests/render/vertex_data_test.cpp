// The vertex data the renderer uploads, built on the CPU.
#include "render/vertex_data.h"

#include <gtest/gtest.h>

#include <set>

#include "test_scenes.h"

namespace autocage::render {
namespace {

glm::vec3 g(const Vec3& v) { return glm::vec3(v.x(), v.y(), v.z()); }

TEST(VertexData, SmoothNormalsAreAreaWeighted) {
  // Vertex 0 is shared by a triangle of area 0.5 in the z=0 plane (normal +z) and one of area 1.5
  // in the x=0 plane (normal +x): the normal leans 3:1 towards +x.
  Mesh m;
  m.V = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {0, 3, 0}, {0, 0, 1}};
  m.V[3] = m.V[0];
  m.F = {{0, 1, 2}, {0, 4, 5}};
  const SurfaceData d = smooth_surface(m);
  ASSERT_EQ(d.vertices.size(), 6u);
  ASSERT_EQ(d.indices.size(), 6u);
  const glm::vec3 expected = glm::normalize(glm::vec3(3, 0, 1));
  EXPECT_NEAR(glm::distance(d.vertices[0].normal, expected), 0, 1e-5);
  EXPECT_NEAR(glm::distance(d.vertices[1].normal, glm::vec3(0, 0, 1)), 0, 1e-6);
  EXPECT_NEAR(glm::distance(d.vertices[3].normal, glm::vec3(0, 1, 0)), 0, 1e-6);  // unused
}

TEST(VertexData, SmoothNormalsOfASpherePointOutwards) {
  const Mesh s = test::sphere_mesh({1, 2, 3}, 2.0);
  const SurfaceData d = smooth_surface(s, {0.5f, 0.5f, 0.5f});
  for (size_t i = 0; i < s.V.size(); ++i) {
    const glm::vec3 radial = glm::normalize(g(s.V[i]) - glm::vec3(1, 2, 3));
    EXPECT_GT(glm::dot(d.vertices[i].normal, radial), 0.99f) << i;
    EXPECT_EQ(d.vertices[i].color, glm::vec3(0.5f));
  }
}

TEST(VertexData, FacetedSurfaceDuplicatesVerticesPerFace) {
  const Mesh b = test::box_mesh({0, 0, 0}, {1, 2, 3});
  const SurfaceData d = faceted_surface(b);
  ASSERT_EQ(d.vertices.size(), b.F.size() * 3);
  EXPECT_TRUE(d.indices.empty());
  for (size_t f = 0; f < b.F.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(d.vertices[3 * f + k].position, g(b.V[b.F[f][k]]));
      EXPECT_EQ(d.vertices[3 * f + k].normal, g(face_normal(b, static_cast<int>(f))));
    }
  }
}

TEST(VertexData, MeshEdgesAreUnique) {
  const Mesh b = test::box_mesh({0, 0, 0}, {1, 1, 1});
  const LineData d = mesh_edges(b);
  EXPECT_EQ(d.vertices.size(), 8u);
  ASSERT_EQ(d.indices.size(), 2u * 18);  // 12 box edges and 6 face diagonals
  std::set<std::pair<uint32_t, uint32_t>> seen;
  for (size_t i = 0; i < d.indices.size(); i += 2) {
    EXPECT_TRUE(seen.insert({d.indices[i], d.indices[i + 1]}).second);
  }
}

TEST(VertexData, BoxFacesPointOutwardsAndWindCounterClockwise) {
  Box box;
  box.center = {1, -2, 0.5};
  box.axes = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  box.half = {0.5, 1.0, 2.0};
  SurfaceData s;
  LineData l;
  append_box(box, {1, 0, 0}, &s, &l);
  ASSERT_EQ(s.vertices.size(), 36u);
  ASSERT_EQ(l.vertices.size(), 24u);
  const glm::vec3 c = g(box.center);
  for (size_t t = 0; t < s.vertices.size(); t += 3) {
    const glm::vec3 a = s.vertices[t].position, b = s.vertices[t + 1].position,
                    d = s.vertices[t + 2].position, n = s.vertices[t].normal;
    EXPECT_GT(glm::dot(n, (a + b + d) / 3.0f - c), 0.4f);
    EXPECT_GT(glm::dot(glm::cross(b - a, d - a), n), 0.0f);
  }
  // Twelve edges, each along one box axis with its full length.
  for (size_t i = 0; i < l.vertices.size(); i += 2) {
    const float len = glm::distance(l.vertices[i].position, l.vertices[i + 1].position);
    EXPECT_TRUE(std::abs(len - 1) < 1e-5 || std::abs(len - 2) < 1e-5 || std::abs(len - 4) < 1e-5)
        << len;
  }
}

TEST(VertexData, TreeLeavesTakeTheirDepthsColour) {
  const Mesh b = test::box_mesh({0, 0, 0}, {1, 1, 1});
  const PipelineState s = test::hand_built_state(b);
  SurfaceData surface;
  LineData lines;
  append_tree_leaves(*s.tree, &surface, &lines);
  EXPECT_EQ(surface.vertices.size(), 4u * 36);
  ASSERT_EQ(lines.vertices.size(), 4u * 24);
  for (const LineVertex& v : lines.vertices) EXPECT_EQ(v.color, depth_color(2));
  std::set<std::tuple<float, float, float>> palette;
  for (int depth = 0; depth < 8; ++depth) {
    const glm::vec3 c = depth_color(depth);
    palette.insert({c.r, c.g, c.b});
  }
  EXPECT_EQ(palette.size(), 8u);
}

}  // namespace
}  // namespace autocage::render
