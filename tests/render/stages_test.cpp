// The renderer on the real pipeline: every stage of the default model looks different, and the
// `autocage render` command writes what it is asked for without a display.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/mesh_io.h"
#include "core/pipeline.h"
#include "render/renderer.h"
#include "test_scenes.h"

namespace autocage::render {
namespace {

const std::string kBunny = std::string(AUTOCAGE_ASSETS) + "/bunny.obj";
const std::string kOut = AUTOCAGE_TEST_OUTPUT;

TEST(Stages, EachStageOfTheBunnyLooksDifferent) {
  Pipeline pipeline(read_mesh(kBunny));
  HeadlessContext ctx(160, 120);
  Renderer r;
  r.set_model(pipeline.model());
  Camera cam;
  cam.frame(bounding_box(pipeline.model().V), 160.0f / 120);
  std::vector<std::pair<Stage, Image>> images;
  for (Stage stage : {Stage::Model, Stage::Bv, Stage::Tree, Stage::Hull, Stage::Net, Stage::Cage}) {
    pipeline.run_to(stage);
    ASSERT_EQ(pipeline.state().stage, stage);
    r.set_state(pipeline.state());
    r.draw(Scene::for_stage(stage), cam, 160, 120);
    images.emplace_back(stage, r.read_pixels(160, 120));
    const double c = test::coverage(images.back().second, Scene().background);
    EXPECT_GT(c, 0.05) << stage_name(stage);
    EXPECT_LT(c, 0.95) << stage_name(stage);
  }
  for (size_t i = 0; i < images.size(); ++i) {
    for (size_t j = i + 1; j < images.size(); ++j) {
      EXPECT_GT(test::compare_images(images[i].second, images[j].second).mean, 1.0)
          << stage_name(images[i].first) << " vs " << stage_name(images[j].first);
    }
  }
}

TEST(RenderCommand, WritesTheAskedSizeWithoutADisplay) {
  const std::string out = kOut + "/cli_tree.png";
  std::remove(out.c_str());
  std::string err;
  ASSERT_EQ(test::run_render_cli(
                "'" + kBunny + "' --stage tree --size 200x150 --view front -o '" + out + "'", &err),
            0)
      << err;
  const Image im = read_png(out);
  EXPECT_EQ(im.width, 200);
  EXPECT_EQ(im.height, 150);
  const double c = test::coverage(im, Scene().background);
  EXPECT_GT(c, 0.05);
  EXPECT_LT(c, 0.95);
}

TEST(RenderCommand, ShowsAGivenCageOverTheModel) {
  // A box cage around the bunny, written by hand.
  const Mesh model = read_mesh(kBunny);
  Aabb b = bounding_box(model.V);
  const Vec3 pad = 0.1 * b.extent();
  const Mesh cage = test::box_mesh(b.min - pad, b.max + pad);
  const std::string cage_path = kOut + "/cli_cage.obj";
  {
    std::ofstream f(cage_path);
    for (const Vec3& v : cage.V) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const Tri& t : cage.F) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  const std::string with = kOut + "/cli_with_cage.png", without = kOut + "/cli_model.png";
  std::string err;
  ASSERT_EQ(
      test::run_render_cli(
          "'" + kBunny + "' --cage '" + cage_path + "' --size 120x90 -o '" + with + "'", &err),
      0)
      << err;
  ASSERT_EQ(test::run_render_cli("'" + kBunny + "' --cage '" + cage_path +
                                     "' --show model --size 120x90 -o '" + without + "'",
                                 &err),
            0)
      << err;
  EXPECT_GT(test::compare_images(read_png(with), read_png(without)).mean, 2.0);
}

TEST(RenderCommand, RejectsBadOptionsWithExitCode2) {
  const std::string out = kOut + "/cli_bad.png";
  std::remove(out.c_str());
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"'" + kBunny + "' --size 10x600 -o '" + out + "'", "16 to 8192"},
      {"'" + kBunny + "' --size big -o '" + out + "'", "WIDTHxHEIGHT"},
      {"'" + kBunny + "' --stage leaves -o '" + out + "'", "stages: model, bv, tree"},
      {"'" + kBunny + "' --show model,mesh -o '" + out + "'", "layers: model, bv"},
      {"'" + kBunny + "' --view diagonal -o '" + out + "'", "front, back, side"},
      {"'" + kBunny + "' -o '" + kOut + "/x.jpg'", ".png"},
      {"'" + kBunny + "'", "-o OUT.png"},
      {"'" + kOut + "/missing.obj' -o '" + out + "'", "missing.obj"},
  };
  for (const Case& c : cases) {
    std::string err;
    EXPECT_EQ(test::run_render_cli(c.args, &err), 2) << c.args << ": " << err;
    EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << ": " << err;
  }
  EXPECT_FALSE(std::ifstream(out).good()) << "no image on failure";
}

TEST(RenderCommand, HelpDocumentsEveryOption) {
  const std::string out_path = kOut + "/cli_help.txt";
  const int status = std::system(
      ("'" + std::string(AUTOCAGE_CLI) + "' render --help >'" + out_path + "'").c_str());
  ASSERT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(out_path);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* option : {"--output", "--stage", "--cage", "--show", "--size", "--view"}) {
    EXPECT_NE(ss.str().find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace autocage::render
