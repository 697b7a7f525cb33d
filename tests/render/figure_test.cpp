// Figure 1 (`autocage render --figure`): six non-blank panels, each with its own caption, at the
// asked size, without a display; and the tiled offscreen images it is made of.
#include "render/figure.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/errors.h"
#include "render/text.h"
#include "test_scenes.h"

namespace autocage::render {
namespace {

const std::string kBunny = std::string(AUTOCAGE_ASSETS) + "/bunny.obj";
const std::string kOut = AUTOCAGE_TEST_OUTPUT;

// The pixels of rectangle [x, x + w) x [y, y + h) of `image`.
Image crop(const Image& image, int x, int y, int w, int h) {
  Image out;
  out.width = w;
  out.height = h;
  for (int row = y; row < y + h; ++row) {
    const auto* begin = &image.rgba[(static_cast<size_t>(row) * image.width + x) * 4];
    out.rgba.insert(out.rgba.end(), begin, begin + static_cast<size_t>(w) * 4);
  }
  return out;
}

TEST(Figure, SixLabelledPanelsAtTheAskedSizeWithoutADisplay) {
  const std::string out = kOut + "/figure.png";
  std::remove(out.c_str());
  std::string err;
  ASSERT_EQ(
      test::run_render_cli("'" + kBunny + "' --figure -o '" + out + "' --size 1800x1200", &err), 0)
      << err;
  const Image figure = read_png(out);
  ASSERT_EQ(figure.width, 1800);
  ASSERT_EQ(figure.height, 1200);
  const Font font(Font::default_path());
  std::vector<Image> pictures;
  for (int i = 0; i < kFigurePanels; ++i) {
    const FigureCell c = figure_cell(i, figure.width, figure.height);
    // The picture is not blank: a good part of it is not the white ground.
    pictures.push_back(crop(figure, c.x, c.y, c.width, c.height));
    const double covered = test::coverage(pictures.back(), glm::vec3(1.0f));
    EXPECT_GT(covered, 0.05) << figure_label(i);
    EXPECT_LT(covered, 0.9) << figure_label(i);
    // The strip under it carries this panel's caption: the caption alone on white, drawn where
    // the figure draws it, gives the same pixels; and there is ink.
    Image alone;
    alone.width = figure.width;
    alone.height = figure.height;
    alone.rgba.assign(figure.rgba.size(), 255);
    draw_figure_label(alone, i, font);
    const Image strip = crop(figure, c.x, c.label_y, c.width, c.label_height);
    const Image expected = crop(alone, c.x, c.label_y, c.width, c.label_height);
    EXPECT_EQ(strip.rgba, expected.rgba) << figure_label(i);
    const double ink = test::coverage(strip, glm::vec3(1.0f));
    EXPECT_GT(ink, 0.01) << figure_label(i);
    EXPECT_LT(ink, 0.5) << figure_label(i);
  }
  // Each panel shows something else.
  for (int i = 0; i < kFigurePanels; ++i) {
    for (int j = i + 1; j < kFigurePanels; ++j) {
      EXPECT_GT(test::compare_images(pictures[i], pictures[j]).off, 0.003)
          << figure_label(i) << " vs " << figure_label(j);
    }
  }
  EXPECT_NE(err.find("Figure 1"), std::string::npos) << err;
}

TEST(Figure, RefusesWhatItCannotDraw) {
  std::string err;
  const std::string out = kOut + "/figure_bad.png";
  EXPECT_EQ(test::run_render_cli("'" + kBunny + "' --figure --stage hull -o '" + out + "'", &err),
            2);
  EXPECT_NE(err.find("--figure"), std::string::npos) << err;
  EXPECT_EQ(test::run_render_cli("'" + kBunny + "' --figure --size 50x40 -o '" + out + "'", &err),
            2);
  EXPECT_NE(err.find("96x64"), std::string::npos) << err;
  std::ifstream in(out);
  EXPECT_FALSE(in.good());
}

TEST(Text, DrawsInkWhereItsWidthSays) {
  const Font font(Font::default_path());
  Image image;
  image.width = 300;
  image.height = 60;
  image.rgba.assign(300 * 60 * 4, 255);
  const std::string text = "(c) A bounding volume tree.";
  const int w = font.width(text, 20);
  EXPECT_GT(w, 150);
  EXPECT_LT(w, 290);
  font.draw(image, 10, 40, text, 20, glm::vec3(0.0f));
  int x_min = 300, x_max = -1, y_min = 60, y_max = -1;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 300; ++x) {
      if (image.rgba[(y * 300 + x) * 4] < 128) {
        x_min = std::min(x_min, x);
        x_max = std::max(x_max, x);
        y_min = std::min(y_min, y);
        y_max = std::max(y_max, y);
      }
    }
  }
  EXPECT_NEAR(x_min, 10, 3);
  EXPECT_NEAR(x_max, 10 + w, 4);
  EXPECT_GE(y_min, 40 - 20);
  EXPECT_LE(y_max, 40 + 6);  // the descenders of "(" and "y"
  EXPECT_THROW(Font("/no/such/font.ttf"), IoError);
}

TEST(RenderImage, TilesGiveTheImageOfOneDraw) {
  // An image wider than a tile, drawn in two, against the same image drawn at once.
  const int w = kImageTile + 300, h = 200;
  HeadlessContext ctx(w, h);
  Renderer r;
  const Mesh model = test::sphere_mesh({0, 0, 0}, 1);
  r.set_model(model);
  r.set_state(test::hand_built_state(model));
  Scene scene = Scene::for_stage(Stage::Cage);
  Camera cam;
  cam.set_view("iso");
  cam.frame(bounding_box(model.V), static_cast<float>(w) / h);
  r.draw(scene, cam, w, h);
  const Image once = r.read_pixels(w, h);
  const Image tiled = r.render_image(scene, cam, w, h);
  ASSERT_EQ(tiled.width, w);
  ASSERT_EQ(tiled.height, h);
  const test::ImageDiff d = test::compare_images(once, tiled);
  EXPECT_LT(d.mean, 0.5);
  EXPECT_LT(d.off, 0.002);
  EXPECT_THROW(r.render_image(scene, cam, kMaxImageSize + 1, 10), OptionError);
}

}  // namespace
}  // namespace autocage::render
