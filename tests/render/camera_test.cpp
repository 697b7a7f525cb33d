// The orbit camera, no GL: framing, orbiting, panning, zooming and named views.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace autocage::render {
namespace {

Aabb make_box(const Vec3& lo, const Vec3& hi) {
  Aabb b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

// Largest |x/w| or |y/w| over the box's corners, or +inf if one lies outside the clip volume.
double max_ndc_extent(const Camera& cam, const Aabb& box, float aspect) {
  const glm::mat4 clip = cam.projection(aspect) * cam.view();
  double extent = 0;
  for (int i = 0; i < 8; ++i) {
    const glm::vec4 p = clip * glm::vec4((i & 1 ? box.max : box.min).x(),
                                         (i & 2 ? box.max : box.min).y(),
                                         (i & 4 ? box.max : box.min).z(), 1.0f);
    if (p.w <= 0 || std::abs(p.x) > p.w || std::abs(p.y) > p.w || std::abs(p.z) > p.w) {
      return INFINITY;
    }
    extent = std::max({extent, double(std::abs(p.x / p.w)), double(std::abs(p.y / p.w))});
  }
  return extent;
}

TEST(Camera, FramePutsEveryCornerInsideTheClipVolumeAndFillsTheView) {
  const Aabb boxes[] = {make_box({-1, -1, -1}, {1, 1, 1}), make_box({10, 20, 30}, {10.5, 24, 30.2}),
                        make_box({-0.01, 0, 0}, {0.01, 0.002, 5}),
                        make_box({-3, -3, 0}, {3, 3, 0})};  // flat
  const char* views[] = {"front", "back", "side", "left", "top", "bottom", "iso", "30,20",
                         "200,-45", "-123.5,70"};
  for (int b = 0; b < 4; ++b) {
    const Aabb& box = boxes[b];
    for (const char* view : views) {
      for (float aspect : {0.5f, 1.0f, 4.0f / 3.0f, 16.0f / 9.0f, 3.0f}) {
        Camera cam;
        cam.set_view(view);
        cam.frame(box, aspect);
        const double extent = max_ndc_extent(cam, box, aspect);
        EXPECT_LE(extent, 0.95) << view << " aspect " << aspect;
        // The box spans a good part of the tighter side, not a speck in the middle (the needle
        // seen end-on is a speck whatever the distance: its near end must stay past the near
        // plane).
        if (b != 2) {
          EXPECT_GE(extent, 0.6) << view << " aspect " << aspect;
        }
        const glm::vec3 c(box.center().x(), box.center().y(), box.center().z());
        EXPECT_NEAR(glm::distance(cam.target, c), 0.0f, 1e-4f * (1 + glm::length(c)));
      }
    }
  }
}

TEST(Camera, FrameOfAnEmptyBoxChangesNothing) {
  Camera cam;
  const Camera before = cam;
  cam.frame(Aabb());
  EXPECT_EQ(cam.distance, before.distance);
  EXPECT_EQ(cam.target, before.target);
}

TEST(Camera, OrbitKeepsTheDistanceAndClampsElevation) {
  Camera cam;
  cam.target = {1, 2, 3};
  cam.distance = 7;
  for (int i = 0; i < 50; ++i) {
    cam.orbit(37.0f, 11.0f);
    EXPECT_NEAR(glm::distance(cam.eye(), cam.target), 7.0f, 1e-4f);
    EXPECT_LE(cam.elevation, 89.0f);
    EXPECT_GE(cam.elevation, -89.0f);
  }
  EXPECT_FLOAT_EQ(cam.elevation, 89.0f);
  cam.orbit(0, -500);
  EXPECT_FLOAT_EQ(cam.elevation, -89.0f);
  EXPECT_NEAR(glm::distance(cam.eye(), cam.target), 7.0f, 1e-4f);
  // The view matrix sends the target straight ahead of the eye.
  const glm::vec4 t = cam.view() * glm::vec4(cam.target, 1.0f);
  EXPECT_NEAR(t.x, 0, 1e-4);
  EXPECT_NEAR(t.y, 0, 1e-4);
  EXPECT_NEAR(t.z, -7, 1e-4);
}

TEST(Camera, PanMovesAcrossTheViewAndZoomScalesDistance) {
  Camera cam;
  cam.set_view("iso");
  const glm::vec3 forward = glm::normalize(cam.target - cam.eye());
  cam.pan(0.5f, -0.25f);
  const glm::vec3 moved = cam.target;
  EXPECT_GT(glm::length(moved), 0.1f);
  EXPECT_NEAR(glm::dot(moved, forward), 0.0f, 1e-5f);  // no move along the view direction
  // dx moves right on screen: the old target now lies left of centre.
  const glm::vec4 old_target = cam.view() * glm::vec4(0, 0, 0, 1);
  EXPECT_LT(old_target.x, 0);
  EXPECT_GT(old_target.y, 0);
  cam.zoom(0.5f);
  EXPECT_FLOAT_EQ(cam.distance, 1.5f);
  cam.zoom(0);  // ignored
  cam.zoom(-2);
  EXPECT_FLOAT_EQ(cam.distance, 1.5f);
}

TEST(Camera, NamedViewsLookFromTheirSide) {
  struct Case {
    const char* name;
    glm::vec3 eye_direction;
  };
  const Case cases[] = {{"front", {0, 0, 1}}, {"back", {0, 0, -1}}, {"side", {1, 0, 0}},
                        {"right", {1, 0, 0}}, {"left", {-1, 0, 0}}, {"top", {0, 1, 0}},
                        {"bottom", {0, -1, 0}}, {"iso", glm::normalize(glm::vec3(1, 1, 1))}};
  for (const Case& c : cases) {
    Camera cam;
    cam.set_view(c.name);
    const glm::vec3 d = glm::normalize(cam.eye() - cam.target);
    EXPECT_GT(glm::dot(d, c.eye_direction), 0.999f) << c.name;
  }
}

TEST(Camera, SetViewParsesAzimuthElevation) {
  Camera cam;
  cam.set_view("30,20");
  EXPECT_FLOAT_EQ(cam.azimuth, 30);
  EXPECT_FLOAT_EQ(cam.elevation, 20);
  cam.set_view("-45.5,-10");
  EXPECT_FLOAT_EQ(cam.azimuth, -45.5f);
  EXPECT_FLOAT_EQ(cam.elevation, -10);
  cam.set_view("0,90");  // allowed, clamped off the pole
  EXPECT_FLOAT_EQ(cam.elevation, 89);
}

TEST(Camera, SetViewRejectsWhatItDoesNotKnow) {
  for (const char* bad : {"", "Front", "sideways", "30", "30,", ",20", "a,b", "30,20,10", "30;20",
                          "30,91", "30,-120", "nan,0", "1e999,0"}) {
    Camera cam;
    try {
      cam.set_view(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const OptionError& e) {
      EXPECT_NE(std::string(e.what()).find("front, back, side"), std::string::npos) << e.what();
    }
    EXPECT_FLOAT_EQ(cam.azimuth, Camera().azimuth) << bad;  // left unchanged
  }
}

}  // namespace
}  // namespace autocage::render
