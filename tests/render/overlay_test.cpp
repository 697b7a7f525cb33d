// The overlay the viewer teaches with: marks drawn over everything, boxes among the translucent
// surfaces, and colours given to the cage's vertices; the frame caches see them change.
#include <gtest/gtest.h>

#include "render/renderer.h"
#include "test_scenes.h"

namespace autocage::render {
namespace {

constexpr int kW = 160, kH = 120;

struct Fixture {
  HeadlessContext ctx{kW, kH};
  Renderer r;
  Mesh model = test::sphere_mesh({0, 0, 0}, 1);
  PipelineState state = test::hand_built_state(model);
  Camera cam;
  Fixture() {
    r.set_model(model);
    r.set_state(state);
    cam.set_view("front");
    cam.frame(bounding_box(state.cage->V), static_cast<float>(kW) / kH);
  }
  Image draw(const Scene& scene) {
    r.draw(scene, cam, kW, kH);
    return r.read_pixels(kW, kH);
  }
};

// A pixel of a kept image (not of a temporary: the pointer would outlive it).
const uint8_t* at(const Image&& im, int x, int y) = delete;
const uint8_t* at(const Image& im, int x, int y) {
  return &im.rgba[(size_t(y) * im.width + x) * 4];
}

TEST(Overlay, PointsShowOverEverythingWhereTheyAre) {
  Fixture f;
  const Scene scene = Scene::for_stage(Stage::Cage);
  const Image plain = f.draw(scene);
  // A red point at the centre of the sphere: behind its front, yet drawn.
  Overlay o;
  o.points.push_back({12, {{glm::vec3(0.0f), glm::vec3(1, 0, 0)}}});
  f.r.set_overlay(o);
  const Image marked = f.draw(scene);
  const uint8_t* c = at(marked, kW / 2, kH / 2);
  EXPECT_GT(c[0], 200);
  EXPECT_LT(c[1], 60);
  EXPECT_LT(c[2], 60);
  // Nothing changed far from it.
  for (int x : {5, kW - 5}) {
    for (int y : {5, kH - 5}) {
      for (int k = 0; k < 3; ++k) EXPECT_EQ(at(marked, x, y)[k], at(plain, x, y)[k]);
    }
  }
  // An empty overlay gives the plain image back.
  f.r.set_overlay(Overlay());
  EXPECT_EQ(f.draw(scene).rgba, plain.rgba);
}

TEST(Overlay, BoxesAndLinesDraw) {
  Fixture f;
  const Scene scene = Scene::for_stage(Stage::Model);
  const Image plain = f.draw(scene);
  Overlay o;
  append_cube(Vec3(-2, -2, -2), 4.0, glm::vec3(0, 0, 1), &o.boxes, &o.box_edges);
  o.lines.vertices = {{glm::vec3(-3, 0, 0), glm::vec3(0, 1, 0)},
                      {glm::vec3(3, 0, 0), glm::vec3(0, 1, 0)}};
  f.r.set_overlay(o);
  const Image marked = f.draw(scene);
  EXPECT_GT(test::compare_images(plain, marked).off, 0.2);  // the blue cube over it all
  const uint8_t* c = at(marked, kW / 2, kH / 2);            // the green line, over the model
  EXPECT_GT(c[1], 200);
  EXPECT_LT(c[0], 80);
}

TEST(Overlay, CageColoursReplaceTheLayerColour) {
  Fixture f;
  Scene scene = Scene::for_stage(Stage::Cage);
  scene[Layer::Cage].color = glm::vec3(1.0f);
  scene[Layer::Cage].opacity = 1.0f;
  scene[Layer::Cage].wire = false;
  scene[Layer::Model].visible = false;
  const Image plain = f.draw(scene);
  const std::vector<glm::vec3> blue(f.state.cage->V.size(), glm::vec3(0, 0, 1));
  f.r.set_state(f.state, &blue);
  const Image coloured = f.draw(scene);
  const uint8_t* c = at(coloured, kW / 2, kH / 2);
  EXPECT_GT(c[2], 2 * std::max<int>(c[0], c[1]) + 20);
  EXPECT_GT(test::compare_images(plain, coloured).off, 0.2);
  // Same colours again: nothing to upload; none: the plain cage.
  const size_t uploads = f.r.upload_count();
  f.r.set_state(f.state, &blue);
  EXPECT_EQ(f.r.upload_count(), uploads);
  f.r.set_state(f.state);
  EXPECT_EQ(f.draw(scene).rgba, plain.rgba);
}

TEST(Overlay, TheNetTakesTheCagesColoursWhileItIsTheCage) {
  Fixture f;
  PipelineState s = f.state;
  s.stage = Stage::Net;
  s.cage = s.net;
  Scene scene = Scene::for_stage(Stage::Net);
  scene[Layer::Net].color = glm::vec3(1.0f);
  scene[Layer::Net].opacity = 1.0f;
  scene[Layer::Net].wire = false;
  scene[Layer::Net].points = false;
  scene[Layer::Model].visible = false;
  f.r.set_state(s);
  const Image plain = f.draw(scene);
  const std::vector<glm::vec3> red(s.net->V.size(), glm::vec3(1, 0, 0));
  f.r.set_state(s, &red);
  const Image coloured = f.draw(scene);
  const uint8_t* c = at(coloured, kW / 2, kH / 2);
  EXPECT_GT(c[0], 2 * std::max<int>(c[1], c[2]) + 20);
  EXPECT_GT(test::compare_images(plain, coloured).off, 0.1);
}

TEST(Overlay, ScaleColoursRunDarkToLight) {
  double last = -1;
  for (double t = 0; t <= 1.0001; t += 0.125) {
    const glm::vec3 c = scale_color(t);
    const double luma = 0.3 * c.r + 0.59 * c.g + 0.11 * c.b;
    EXPECT_GT(luma, last) << t;
    last = luma;
  }
  EXPECT_EQ(scale_color(-3), scale_color(0));
  EXPECT_EQ(scale_color(7), scale_color(1));
}

}  // namespace
}  // namespace autocage::render
