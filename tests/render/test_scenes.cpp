#include "test_scenes.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

namespace autocage::render::test {

Mesh box_mesh(const Vec3& lo, const Vec3& hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.V.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  }
  // Quads counter-clockwise from outside, two triangles each.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.F.push_back({q[0], q[1], q[2]});
    m.F.push_back({q[0], q[2], q[3]});
  }
  return m;
}

Mesh sphere_mesh(const Vec3& center, double radius, int stacks, int slices) {
  Mesh m;
  m.V.push_back(center + Vec3(0, radius, 0));
  for (int i = 1; i < stacks; ++i) {
    const double theta = M_PI * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * M_PI * j / slices;
      m.V.push_back(center + radius * Vec3(std::sin(theta) * std::sin(phi), std::cos(theta),
                                           std::sin(theta) * std::cos(phi)));
    }
  }
  m.V.push_back(center - Vec3(0, radius, 0));
  const int south = static_cast<int>(m.V.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m.F.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      m.F.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.F.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  for (int j = 0; j < slices; ++j)
    m.F.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
  return m;
}

namespace {

Box aabb_box(const Aabb& a) {
  Box b;
  b.center = a.center();
  b.half = 0.5 * a.extent();
  return b;
}

Mesh grown_box(const Aabb& a, double factor) {
  const Vec3 pad = 0.5 * factor * a.extent();
  return box_mesh(a.min - pad, a.max + pad);
}

}  // namespace

PipelineState hand_built_state(const Mesh& model) {
  const Aabb a = bounding_box(model.V);
  PipelineState s;
  s.stage = Stage::Cage;
  s.bv = aabb_box(a);

  // Root, two halves along y, each halved along x: four leaves at depth 2.
  auto tree = std::make_shared<BvTree>();
  BvNode root;
  root.box = s.bv;
  tree->nodes.push_back(root);
  for (int i = 0; i < 2; ++i) {
    BvNode half;
    half.depth = 1;
    half.parent = 0;
    Aabb h = a;
    (i ? h.min : h.max).y() = a.center().y();
    half.box = aabb_box(h);
    const int hi = static_cast<int>(tree->nodes.size());
    tree->nodes[0].children.push_back(hi);
    tree->nodes.push_back(half);
    for (int j = 0; j < 2; ++j) {
      BvNode q;
      q.depth = 2;
      q.parent = hi;
      Aabb qa = h;
      (j ? qa.min : qa.max).x() = a.center().x();
      q.box = aabb_box(qa);
      tree->nodes[hi].children.push_back(static_cast<int>(tree->nodes.size()));
      tree->leaves.push_back(static_cast<int>(tree->nodes.size()));
      tree->nodes.push_back(q);
    }
  }
  s.tree = tree;
  s.hull = std::make_shared<Mesh>(grown_box(a, 0.10));
  s.shell = std::make_shared<Mesh>(grown_box(a, 0.05));
  s.net = std::make_shared<Mesh>(subdivide_midpoint(grown_box(a, 0.15)));
  s.cage = std::make_shared<Mesh>(sphere_mesh(a.center(), 0.55 * a.diagonal(), 8, 12));
  return s;
}

double coverage(const Image& image, const glm::vec3& background) {
  const int bg[3] = {static_cast<int>(std::lround(background.r * 255)),
                     static_cast<int>(std::lround(background.g * 255)),
                     static_cast<int>(std::lround(background.b * 255))};
  size_t differ = 0;
  for (size_t i = 0; i < image.rgba.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(image.rgba[i + c] - bg[c]) > 2) {
        ++differ;
        break;
      }
    }
  }
  const size_t pixels = image.rgba.size() / 4;
  return pixels ? static_cast<double>(differ) / pixels : 0;
}

ImageDiff compare_images(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size() ||
      a.rgba.empty()) {
    return {255, 1};
  }
  double sum = 0;
  size_t off = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      const int d = std::abs(a.rgba[i + c] - b.rgba[i + c]);
      sum += d;
      worst = std::max(worst, d);
    }
    if (worst > 32) ++off;
  }
  return {sum / a.rgba.size(), static_cast<double>(off) / (a.rgba.size() / 4)};
}

void expect_matches_golden(const Image& image, const std::string& name) {
  const std::string path = std::string(AUTOCAGE_GOLDEN_DIR) + "/" + name + ".png";
  const char* update = std::getenv("AUTOCAGE_UPDATE_GOLDEN");
  if (update && std::strcmp(update, "1") == 0) {
    write_png(path, image);
    std::printf("rewrote %s\n", path.c_str());
    return;
  }
  Image golden;
  try {
    golden = read_png(path);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what() << " (regenerate with AUTOCAGE_UPDATE_GOLDEN=1)";
    return;
  }
  const ImageDiff d = compare_images(image, golden);
  EXPECT_LT(d.mean, 2.0) << name << ": mean absolute difference (0-255) against " << path;
  EXPECT_LT(d.off, 0.01) << name << ": fraction of pixels off by more than 32 against " << path;
  if (d.mean >= 2.0 || d.off >= 0.01) {
    const std::string actual = std::string(AUTOCAGE_TEST_OUTPUT) + "/" + name + ".actual.png";
    write_png(actual, image);
    ADD_FAILURE() << "the rendered image is in " << actual;
  }
}

int run_render_cli(const std::string& args, std::string* err) {
  const ::testing::TestInfo* running = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string err_path = std::string(AUTOCAGE_TEST_OUTPUT) + "/cli_stderr_" +
                               running->test_suite_name() + "_" + running->name() + ".txt";
  const std::string cmd =
      "env -u DISPLAY '" + std::string(AUTOCAGE_CLI) + "' render " + args + " 2>'" + err_path + "'";
  const int status = std::system(cmd.c_str());
  std::ifstream in(err_path);
  std::stringstream ss;
  ss << in.rdbuf();
  *err = ss.str();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace autocage::render::test
