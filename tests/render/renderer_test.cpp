// The renderer under OSMesa: sizes, coverage, lighting, anti-aliasing, translucency, layers,
// upload skipping and golden images of built-in meshes.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "core/errors.h"
#include "render/gl.h"
#include "render/shaders.h"
#include "test_scenes.h"

namespace autocage::render {
namespace {

using test::box_mesh;
using test::coverage;
using test::sphere_mesh;

Camera framed(const Mesh& mesh, const std::string& view, int w, int h) {
  Camera cam;
  cam.set_view(view);
  cam.frame(bounding_box(mesh.V), static_cast<float>(w) / h);
  return cam;
}

Image render(Renderer& r, const Scene& scene, const Camera& cam, int w, int h) {
  r.draw(scene, cam, w, h);
  return r.read_pixels(w, h);
}

Scene model_only() { return Scene::for_stage(Stage::Model); }

int pixel(const Image& im, int x, int y, int c) {
  return im.rgba[(size_t(y) * im.width + x) * 4 + c];
}

TEST(Shaders, AreEmbedded) {
  for (const char* name :
       {"surface.vert", "surface.frag", "line.vert", "line.frag", "point.frag"}) {
    const char* source = find_shader(name);
    ASSERT_NE(source, nullptr) << name;
    EXPECT_EQ(std::string(source).rfind("#version 330 core", 0), 0u) << name;
  }
  EXPECT_EQ(find_shader("missing.vert"), nullptr);
}

TEST(Renderer, RendersAtTheAskedSizeOnTheBackground) {
  HeadlessContext ctx(123, 77);
  EXPECT_EQ(ctx.width(), 123);
  EXPECT_EQ(ctx.height(), 77);
  Renderer r;
  Scene scene = model_only();
  scene.background = {0.1f, 0.2f, 0.3f};
  const Image im = render(r, scene, Camera(), 123, 77);  // no model set: background only
  ASSERT_EQ(im.width, 123);
  ASSERT_EQ(im.height, 77);
  ASSERT_EQ(im.rgba.size(), 123u * 77 * 4);
  for (size_t i = 0; i < im.rgba.size(); i += 4) {
    ASSERT_NEAR(im.rgba[i], 26, 1);
    ASSERT_NEAR(im.rgba[i + 1], 51, 1);
    ASSERT_NEAR(im.rgba[i + 2], 76, 1);
    ASSERT_EQ(im.rgba[i + 3], 255);
  }
}

TEST(Renderer, FramedModelCoversAGoodPartOfTheImage) {
  HeadlessContext ctx(200, 150);
  Renderer r;
  const Scene scene = model_only();
  for (const Mesh& m : {sphere_mesh({0, 0, 0}, 1), box_mesh({-1, 0, 2}, {3, 0.5, 2.5})}) {
    r.set_model(m);
    for (const char* view : {"front", "iso", "top", "-70,30"}) {
      const double c =
          coverage(render(r, scene, framed(m, view, 200, 150), 200, 150), scene.background);
      EXPECT_GT(c, 0.05) << view;
      EXPECT_LT(c, 0.95) << view;
    }
  }
}

TEST(Renderer, ImageRowsRunTopToBottom) {
  HeadlessContext ctx(64, 64);
  Renderer r;
  // A box in the upper half of the view only.
  const Mesh m = box_mesh({-1, 0.2, 0}, {1, 1, 0.1});
  r.set_model(m);
  Camera cam;
  cam.set_view("front");
  cam.target = {0, 0, 0};
  cam.distance = 5;
  const Image im = render(r, model_only(), cam, 64, 64);
  const glm::vec3 bg = model_only().background;
  Image top = im, bottom = im;
  top.height = bottom.height = 32;
  top.rgba.resize(im.rgba.size() / 2);
  bottom.rgba.assign(im.rgba.begin() + im.rgba.size() / 2, im.rgba.end());
  EXPECT_GT(coverage(top, bg), 0.1);
  EXPECT_EQ(coverage(bottom, bg), 0.0);
}

TEST(Renderer, LightingShadesAndFlatModeDoesNot) {
  HeadlessContext ctx(96, 96);
  Renderer r;
  const Mesh s = sphere_mesh({0, 0, 0}, 1, 32, 64);
  r.set_model(s);
  const Camera cam = framed(s, "front", 96, 96);
  Scene scene = model_only();
  scene.msaa = false;  // no blended edges: every covered pixel is the sphere's own
  auto covered_range = [&](const Image& im) {
    int lo = 255, hi = 0;
    const glm::ivec3 bg = glm::ivec3(glm::round(scene.background * 255.0f));
    for (size_t i = 0; i < im.rgba.size(); i += 4) {
      if (std::abs(im.rgba[i] - bg.r) <= 2 && std::abs(im.rgba[i + 2] - bg.b) <= 2) continue;
      lo = std::min<int>(lo, im.rgba[i]);
      hi = std::max<int>(hi, im.rgba[i]);
    }
    return std::pair<int, int>(lo, hi);
  };
  const auto lit = covered_range(render(r, scene, cam, 96, 96));
  EXPECT_GT(lit.second - lit.first, 60) << "a lit sphere shades from its rim to its highlight";
  scene.lighting = false;
  const Image flat = render(r, scene, cam, 96, 96);
  const auto unlit = covered_range(flat);
  EXPECT_LE(unlit.second - unlit.first, 1);
  EXPECT_NEAR(pixel(flat, 48, 48, 0), std::lround(scene[Layer::Model].color.r * 255), 1);
}

TEST(Renderer, MultisamplingBlendsEdgesAndCanBeTurnedOff) {
  HeadlessContext ctx(80, 80);
  Renderer r;
  const Mesh s = sphere_mesh({0, 0, 0}, 1);
  r.set_model(s);
  Scene scene = model_only();
  scene.lighting = false;  // two colours only, unless edges are blended
  scene.background = {0, 0, 0};
  scene[Layer::Model].color = {1, 1, 1};
  const Camera cam = framed(s, "front", 80, 80);
  auto distinct_reds = [](const Image& im) {
    std::set<int> v;
    for (size_t i = 0; i < im.rgba.size(); i += 4) v.insert(im.rgba[i]);
    return v.size();
  };
  scene.msaa = true;
  EXPECT_GE(distinct_reds(render(r, scene, cam, 80, 80)), 4u);
  scene.msaa = false;
  EXPECT_EQ(distinct_reds(render(r, scene, cam, 80, 80)), 2u);
}

TEST(Renderer, ResolvesIntoTheFramebufferBoundAtDraw) {
  HeadlessContext ctx(40, 30);
  Renderer r;
  r.set_model(sphere_mesh({0, 0, 0}, 1));
  Scene scene = model_only();
  scene.background = {0, 0, 1};
  r.draw(scene, Camera(), 40, 30);  // the default framebuffer: blue

  gl::Framebuffer target(40, 30, 0);
  target.bind();
  scene.background = {1, 0, 0};
  r.draw(scene, Camera(), 40, 30);
  EXPECT_EQ(gl::bound_draw_framebuffer(), target.id()) << "draw() restores the binding";
  const Image into_target = r.read_pixels(40, 30);
  EXPECT_EQ(pixel(into_target, 0, 0, 0), 255);
  EXPECT_EQ(pixel(into_target, 0, 0, 2), 0);

  gl::bind_default_framebuffer();
  const Image untouched = r.read_pixels(40, 30);
  EXPECT_EQ(pixel(untouched, 0, 0, 0), 0);
  EXPECT_EQ(pixel(untouched, 0, 0, 2), 255);
}

TEST(Renderer, TranslucentCageShowsTheModelThroughIt) {
  HeadlessContext ctx(100, 100);
  Renderer r;
  const Mesh model = sphere_mesh({0, 0, 0}, 1);
  r.set_model(model);
  PipelineState state;
  state.stage = Stage::Cage;
  state.cage = std::make_shared<Mesh>(box_mesh({-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}));
  r.set_state(state);
  const Camera cam = framed(*state.cage, "front", 100, 100);
  Scene scene = Scene::for_stage(Stage::Cage);
  scene[Layer::Cage].wire = false;

  const Image both = render(r, scene, cam, 100, 100);
  scene[Layer::Cage].visible = false;
  const Image model_alone = render(r, scene, cam, 100, 100);
  scene[Layer::Cage].visible = true;
  scene[Layer::Model].visible = false;
  const Image cage_alone = render(r, scene, cam, 100, 100);

  // At the centre the sphere shows through the cage, tinted by it.
  for (const Image* other : {&model_alone, &cage_alone}) {
    int diff = 0;
    for (int c = 0; c < 3; ++c) diff += std::abs(pixel(both, 50, 50, c) - pixel(*other, 50, 50, c));
    EXPECT_GT(diff, 20);
  }
  // The cage is tinted red: the red channel gains over the model alone.
  EXPECT_GT(pixel(both, 50, 50, 0) - pixel(both, 50, 50, 2),
            pixel(model_alone, 50, 50, 0) - pixel(model_alone, 50, 50, 2));
  // An opaque cage hides the model.
  scene[Layer::Model].visible = true;
  scene[Layer::Cage].opacity = 1;
  const Image opaque = render(r, scene, cam, 100, 100);
  scene[Layer::Model].visible = false;
  const Image opaque_alone = render(r, scene, cam, 100, 100);
  EXPECT_LT(test::compare_images(opaque, opaque_alone).mean, 0.01);
}

TEST(Renderer, EveryLayerShowsAndEachStageLooksDifferent) {
  HeadlessContext ctx(120, 90);
  Renderer r;
  const Mesh model = sphere_mesh({0, 0, 0}, 1, 16, 32);
  const PipelineState state = test::hand_built_state(model);
  r.set_model(model);
  r.set_state(state);
  const Camera cam = framed(*state.cage, "iso", 120, 90);

  std::vector<Image> images;
  for (Stage stage :
       {Stage::Model, Stage::Bv, Stage::Tree, Stage::Hull, Stage::Shell, Stage::Net, Stage::Cage}) {
    images.push_back(render(r, Scene::for_stage(stage), cam, 120, 90));
  }
  for (size_t i = 0; i < images.size(); ++i) {
    for (size_t j = i + 1; j < images.size(); ++j) {
      EXPECT_GT(test::compare_images(images[i], images[j]).mean, 1.0) << i << " vs " << j;
    }
  }
  // Each layer alone, in each of its modes, draws something.
  for (int i = 0; i < kLayerCount; ++i) {
    for (int mode = 0; mode < 3; ++mode) {
      Scene scene = Scene::for_stage(Stage::Cage);
      for (auto& l : scene.layers) l.visible = false;
      LayerStyle& s = scene.layers[i];
      s.visible = true;
      s.solid = mode == 0;
      s.wire = mode == 1;
      s.points = mode == 2;
      const double c = coverage(render(r, scene, cam, 120, 90), scene.background);
      EXPECT_GT(c, 0.002) << layer_name(static_cast<Layer>(i)) << " mode " << mode;
    }
  }
}

TEST(Renderer, BiggerPointsCoverMore) {
  HeadlessContext ctx(100, 100);
  Renderer r;
  PipelineState state = test::hand_built_state(sphere_mesh({0, 0, 0}, 1, 8, 16));
  r.set_state(state);
  Scene scene = Scene::for_stage(Stage::Net);
  scene[Layer::Model].visible = false;
  scene[Layer::Net].solid = scene[Layer::Net].wire = false;
  const Camera cam = framed(*state.net, "iso", 100, 100);
  scene[Layer::Net].point_size = 2;
  const double small = coverage(render(r, scene, cam, 100, 100), scene.background);
  scene[Layer::Net].point_size = 8;
  const double big = coverage(render(r, scene, cam, 100, 100), scene.background);
  EXPECT_GT(small, 0.001);
  EXPECT_GT(big, 3 * small);
}

TEST(Renderer, UploadsOnlyWhatChanged) {
  HeadlessContext ctx(32, 32);
  Renderer r;
  const Mesh model = sphere_mesh({0, 0, 0}, 1, 8, 16);
  r.set_model(model);
  EXPECT_EQ(r.upload_count(), 1u);
  r.set_model(model);  // same mesh again
  EXPECT_EQ(r.upload_count(), 1u);
  Mesh moved = model;
  moved.V[0].x() += 0.1;
  r.set_model(moved);  // deformed: uploaded again
  EXPECT_EQ(r.upload_count(), 2u);

  PipelineState state = test::hand_built_state(model);
  r.set_state(state);
  const size_t all = r.upload_count();
  EXPECT_EQ(all, 2u + 6);      // bv, tree, hull, shell, net, cage
  PipelineState copy = state;  // shares every product
  r.set_state(copy);
  EXPECT_EQ(r.upload_count(), all);
  copy.cage = std::make_shared<Mesh>(*state.cage);  // a new contraction iteration
  r.set_state(copy);
  EXPECT_EQ(r.upload_count(), all + 1);
  copy.bv.half *= 1.01;
  r.set_state(copy);
  EXPECT_EQ(r.upload_count(), all + 2);

  const Mesh other = box_mesh({0, 0, 0}, {1, 1, 1});
  r.set_cage_override(&other);
  EXPECT_EQ(r.upload_count(), all + 3);
  r.set_state(state);  // the bv and the state's cage change; the override stays on screen
  EXPECT_EQ(r.upload_count(), all + 4);
  r.set_cage_override(nullptr);  // back to the state's cage
  EXPECT_EQ(r.upload_count(), all + 5);
  r.set_cage_override(nullptr);
  EXPECT_EQ(r.upload_count(), all + 5);
}

TEST(Renderer, CageOverrideReplacesTheStatesCage) {
  HeadlessContext ctx(80, 80);
  Renderer r;
  const Mesh model = sphere_mesh({0, 0, 0}, 1, 8, 16);
  PipelineState state = test::hand_built_state(model);
  r.set_state(state);
  Scene scene = Scene::for_stage(Stage::Cage);
  const Camera cam = framed(*state.cage, "iso", 80, 80);
  const Image state_cage = render(r, scene, cam, 80, 80);
  const Mesh small = box_mesh({-0.2, -0.2, -0.2}, {0.2, 0.2, 0.2});
  r.set_cage_override(&small);
  const Image overridden = render(r, scene, cam, 80, 80);
  EXPECT_GT(test::compare_images(state_cage, overridden).mean, 2.0);
  r.set_cage_override(nullptr);
  EXPECT_LT(test::compare_images(state_cage, render(r, scene, cam, 80, 80)).mean, 0.01);
}

TEST(Renderer, DrawsIdenticallyTwice) {
  HeadlessContext ctx(64, 48);
  Renderer r;
  const Mesh model = sphere_mesh({0, 0, 0}, 1, 8, 16);
  r.set_model(model);
  r.set_state(test::hand_built_state(model));
  const Camera cam = framed(model, "iso", 64, 48);
  const Scene scene = Scene::for_stage(Stage::Net);
  const Image a = render(r, scene, cam, 64, 48);
  const Image b = render(r, scene, cam, 64, 48);
  EXPECT_EQ(a.rgba, b.rgba);
}

// What a renderer that has drawn nothing before makes of this frame.
Image fresh_render(const Mesh& model, const PipelineState& state, const Scene& scene,
                   const Camera& cam, int w, int h) {
  Renderer r;
  r.set_model(model);
  r.set_state(state);
  return render(r, scene, cam, w, h);
}

TEST(Renderer, KeptOpaquePassGivesTheSameImagesAsDrawingAfresh) {
  // Repeated frames reuse the opaque pass (the model) while the translucent cage changes, and
  // the whole frame when nothing changed (odd frames); each frame must equal a first draw, also
  // after the model, the camera or a style changes.
  HeadlessContext ctx(96, 72);
  Renderer r;
  Mesh model = sphere_mesh({0, 0, 0}, 1, 12, 24);
  r.set_model(model);
  PipelineState state;
  state.stage = Stage::Contract;
  Scene scene = Scene::for_stage(Stage::Contract);
  Camera cam = framed(model, "iso", 96, 72);
  for (int frame = 0; frame < 10; ++frame) {
    if (frame % 2 == 0 && frame != 8) {  // the contraction's next iteration: a smaller cage
      const double s = 1.6 - 0.08 * frame;
      state.cage = std::make_shared<Mesh>(box_mesh({-s, -s, -s}, {s, s, s}));
      r.set_state(state);
    }
    if (frame == 5) {  // deformation: the model's positions change in place
      for (Vec3& p : model.V) p.x() *= 1.3;
      r.set_model(model);
    }
    if (frame == 6) cam.orbit(25, 10);
    if (frame == 7) scene[Layer::Model].color = {0.3f, 0.6f, 0.9f};
    if (frame == 8) scene[Layer::Cage].wire_color = {0.9f, 0.9f, 0.1f};  // only the last pass
    const Image kept = render(r, scene, cam, 96, 72);
    const Image first = fresh_render(model, state, scene, cam, 96, 72);
    EXPECT_EQ(kept.rgba, first.rgba) << "frame " << frame;
  }
  // Without multisampling nothing is kept, and the images still agree.
  scene.msaa = false;
  for (int frame = 0; frame < 3; ++frame) {
    EXPECT_EQ(render(r, scene, cam, 96, 72).rgba,
              fresh_render(model, state, scene, cam, 96, 72).rgba);
  }
}

TEST(Renderer, RedrawingOnlyAroundAMovedCageGivesTheSameImagesAsDrawingAfresh) {
  // A small cage that jumps across the model: each new one is drawn into the kept frame only
  // around the old and the new cage, so a stale cage left behind or a cut-off new one (wide
  // lines, big points) would differ from a first draw.
  const int w = 160, h = 120;
  HeadlessContext ctx(w, h);
  Renderer r;
  const Mesh model = sphere_mesh({0, 0, 0}, 1, 16, 32);
  r.set_model(model);
  PipelineState state;
  state.stage = Stage::Contract;
  Scene scene = Scene::for_stage(Stage::Contract);
  scene[Layer::Cage].points = true;
  scene[Layer::Cage].point_size = 7;
  scene.line_width = 3;
  const Camera cam = framed(model, "iso", w, h);
  const Vec3 centres[] = {{-0.8, 0.5, 0.4}, {-0.7, 0.45, 0.4}, {0.9, -0.6, 0},   {0.9, -0.6, 0},
                          {0.1, 0.9, -0.5}, {0.0, 0.0, 1.2},   {-0.9, -0.8, 0.3}};
  Image previous;
  for (size_t frame = 0; frame < std::size(centres); ++frame) {
    const Vec3 c = centres[frame], half(0.25, 0.2, 0.3);
    state.cage = std::make_shared<Mesh>(box_mesh(c - half, c + half));
    r.set_state(state);
    const Image kept = render(r, scene, cam, w, h);
    const Image first = fresh_render(model, state, scene, cam, w, h);
    EXPECT_EQ(kept.rgba, first.rgba) << "frame " << frame;
    if (frame > 0 && frame != 3) {
      EXPECT_NE(kept.rgba, previous.rgba) << "frame " << frame;
    }
    previous = kept;
  }
}

// Golden images: fixed views of meshes built here. Regenerate with AUTOCAGE_UPDATE_GOLDEN=1.
TEST(Golden, Box) {
  HeadlessContext ctx(160, 120);
  Renderer r;
  const Mesh m = box_mesh({-1, -0.5, -0.75}, {1, 0.5, 0.75});
  r.set_model(m);
  Scene scene = model_only();
  scene[Layer::Model].wire = true;
  test::expect_matches_golden(render(r, scene, framed(m, "30,20", 160, 120), 160, 120), "box");
}

TEST(Golden, Sphere) {
  HeadlessContext ctx(160, 120);
  Renderer r;
  const Mesh m = sphere_mesh({0, 0, 0}, 1);
  r.set_model(m);
  test::expect_matches_golden(render(r, model_only(), framed(m, "iso", 160, 120), 160, 120),
                              "sphere");
}

TEST(Golden, Stages) {
  HeadlessContext ctx(160, 120);
  Renderer r;
  const Mesh m = sphere_mesh({0, 0, 0}, 1, 16, 32);
  const PipelineState state = test::hand_built_state(m);
  r.set_model(m);
  r.set_state(state);
  const Camera cam = framed(*state.cage, "iso", 160, 120);
  const std::pair<Stage, const char*> stages[] = {
      {Stage::Tree, "tree"}, {Stage::Hull, "hull"}, {Stage::Net, "net"}, {Stage::Cage, "cage"}};
  for (const auto& [stage, name] : stages) {
    test::expect_matches_golden(render(r, Scene::for_stage(stage), cam, 160, 120),
                                std::string("layers-") + name);
  }
}

TEST(Png, RoundTrips) {
  Image im;
  im.width = 5;
  im.height = 3;
  for (int i = 0; i < 5 * 3 * 4; ++i) im.rgba.push_back(static_cast<uint8_t>(i * 17));
  const std::string path = std::string(AUTOCAGE_TEST_OUTPUT) + "/roundtrip.png";
  write_png(path, im);
  const Image back = read_png(path);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgba, im.rgba);
  std::remove(path.c_str());
}

TEST(Png, FailuresRaiseTypedErrorsAndLeaveNothing) {
  Image im;
  im.width = im.height = 2;
  im.rgba.assign(16, 128);
  const std::string dir = std::string(AUTOCAGE_TEST_OUTPUT) + "/no-such-folder";
  EXPECT_THROW(write_png(dir + "/x.png", im), IoError);
  EXPECT_THROW(read_png(dir + "/x.png"), InputError);
  Image bad = im;
  bad.rgba.pop_back();
  EXPECT_THROW(write_png(std::string(AUTOCAGE_TEST_OUTPUT) + "/bad.png", bad), Error);
  // An existing file is replaced whole.
  const std::string path = std::string(AUTOCAGE_TEST_OUTPUT) + "/replace.png";
  write_png(path, im);
  im.rgba.assign(16, 7);
  write_png(path, im);
  EXPECT_EQ(read_png(path).rgba, im.rgba);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace autocage::render
