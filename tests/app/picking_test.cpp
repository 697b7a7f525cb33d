// Deform mode's screen-space picking and dragging: a point is picked where it is drawn, a box
// holds what is drawn inside it, and a drag of N pixels moves the point N pixels on screen.
#include "app/picking.h"

#include <gtest/gtest.h>

namespace autocage::app {
namespace {

render::Camera test_camera() {
  render::Camera camera;
  camera.frame(bounding_box({Vec3(-1, -1, -1), Vec3(1, 1, 1)}), 1280.0f / 800.0f);
  camera.orbit(17, -8);  // not axis-aligned
  return camera;
}

const std::vector<Vec3> kPoints = {Vec3(0, 0, 0), Vec3(0.8, 0.1, -0.3), Vec3(-0.5, 0.6, 0.4),
                                   Vec3(0.2, -0.7, 0.9)};

TEST(Picking, PicksThePointDrawnUnderTheMouse) {
  const ScreenView view = ScreenView::of(test_camera(), 1280, 800);
  for (size_t i = 0; i < kPoints.size(); ++i) {
    glm::vec2 s;
    ASSERT_TRUE(view.project(kPoints[i], s));
    EXPECT_GE(s.x, 0);
    EXPECT_LE(s.x, 1280);
    EXPECT_EQ(pick_nearest(view, kPoints, s + glm::vec2(3, -2), 10), static_cast<int>(i));
  }
  EXPECT_EQ(pick_nearest(view, kPoints, glm::vec2(-50, -50), 10), -1);
}

TEST(Picking, CentreOfTheViewIsTheTarget) {
  const render::Camera camera = test_camera();
  const ScreenView view = ScreenView::of(camera, 1280, 800);
  glm::vec2 s;
  ASSERT_TRUE(view.project(Vec3(camera.target.x, camera.target.y, camera.target.z), s));
  EXPECT_NEAR(s.x, 640, 0.01);
  EXPECT_NEAR(s.y, 400, 0.01);
}

TEST(Picking, BoxHoldsWhatIsDrawnInsideIt) {
  const ScreenView view = ScreenView::of(test_camera(), 1280, 800);
  glm::vec2 a, b;
  ASSERT_TRUE(view.project(kPoints[1], a));
  ASSERT_TRUE(view.project(kPoints[2], b));
  std::vector<int> inside = points_in_rect(view, kPoints, b + glm::vec2(-1), a + glm::vec2(1));
  // Corners given in any order; both ends are inside.
  EXPECT_NE(std::find(inside.begin(), inside.end(), 1), inside.end());
  EXPECT_NE(std::find(inside.begin(), inside.end(), 2), inside.end());
  EXPECT_TRUE(points_in_rect(view, kPoints, glm::vec2(0), glm::vec2(5)).empty());
  EXPECT_EQ(points_in_rect(view, kPoints, glm::vec2(0), glm::vec2(1280, 800)).size(), 4u);
}

TEST(Picking, DragMovesThePointWithTheMouse) {
  const render::Camera camera = test_camera();
  const ScreenView view = ScreenView::of(camera, 1280, 800);
  const Vec3 anchor = kPoints[3];
  glm::vec2 before, after;
  ASSERT_TRUE(view.project(anchor, before));
  const Vec3 moved = anchor + drag_offset(camera, 800, anchor, 40, -25, -1);
  ASSERT_TRUE(view.project(moved, after));
  // Perspective: the plane through the anchor maps pixels to units exactly only at the anchor,
  // so allow a pixel.
  EXPECT_NEAR(after.x - before.x, 40, 1.0);
  EXPECT_NEAR(after.y - before.y, -25, 1.0);
}

TEST(Picking, AxisDragMovesAlongThatAxisOnly) {
  const render::Camera camera = test_camera();
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 offset = drag_offset(camera, 800, kPoints[1], 30, 20, axis);
    for (int k = 0; k < 3; ++k) {
      if (k == axis) {
        EXPECT_NE(offset[k], 0) << axis;
      } else {
        EXPECT_EQ(offset[k], 0) << axis;
      }
    }
  }
  // Looking straight down the z axis, a z drag cannot follow the mouse: no move at all.
  render::Camera front;
  front.set_view("front");
  EXPECT_EQ(drag_offset(front, 800, Vec3::Zero(), 30, 20, 2), Vec3::Zero());
  // Dragging right in the front view moves +x.
  EXPECT_GT(drag_offset(front, 800, Vec3::Zero(), 30, 0, 0).x(), 0);
  EXPECT_GT(drag_offset(front, 800, Vec3::Zero(), 0, -30, -1).y(), 0);  // up on screen: +y
}

}  // namespace
}  // namespace autocage::app
