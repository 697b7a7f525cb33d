// Frame-rate arithmetic: the ring keeps the newest frames in order, and the summary's mean and
// nearest-rank percentile are the ones a reader would compute by hand.
#include "app/frame_stats.h"

#include <gtest/gtest.h>

namespace autocage::app {
namespace {

TEST(FrameStats, TheRingKeepsTheNewestFramesOldestFirst) {
  FrameHistory h;
  EXPECT_TRUE(recent_frames(h).empty());
  record_frame(h, 1);
  record_frame(h, 2);
  EXPECT_EQ(recent_frames(h), (std::vector<double>{1, 2}));
  for (size_t i = 0; i < kFrameHistory + 5; ++i) record_frame(h, 10.0 + static_cast<double>(i));
  const std::vector<double> kept = recent_frames(h);
  ASSERT_EQ(kept.size(), kFrameHistory);
  EXPECT_EQ(kept.front(), 15.0);  // the first 5 of the second run (and both early ones) fell out
  EXPECT_EQ(kept.back(), 10.0 + static_cast<double>(kFrameHistory + 4));
}

TEST(FrameStats, SteadyFramesGiveTheirRate) {
  const FrameStats s = summarize_frames(std::vector<double>(50, 0.025));
  EXPECT_EQ(s.frames, 50);
  EXPECT_NEAR(s.mean_fps, 40, 1e-9);
  EXPECT_NEAR(s.mean_ms, 25, 1e-9);
  EXPECT_NEAR(s.p95_ms, 25, 1e-9);
  EXPECT_NEAR(s.p5_fps, 40, 1e-9);
  EXPECT_NEAR(s.max_ms, 25, 1e-9);
}

TEST(FrameStats, ThePercentileSeesTheSlowFramesTheMeanHides) {
  // 100 frames: 90 of 10 ms, 10 of 100 ms (out of order). The 95th by rank is a slow one.
  std::vector<double> frames;
  for (int i = 0; i < 100; ++i) frames.push_back(i % 10 == 3 ? 0.1 : 0.01);
  const FrameStats s = summarize_frames(frames);
  EXPECT_NEAR(s.mean_ms, 19, 1e-9);          // (90 * 10 + 10 * 100) / 100
  EXPECT_NEAR(s.mean_fps, 100 / 1.9, 1e-9);  // frames over the total time
  EXPECT_NEAR(s.p95_ms, 100, 1e-9);
  EXPECT_NEAR(s.p5_fps, 10, 1e-9);
  EXPECT_NEAR(s.max_ms, 100, 1e-9);
  // With only 4 slow frames of 100, 95% of them are at most 10 ms.
  for (int i = 0; i < 100; ++i) frames[i] = i < 4 ? 0.1 : 0.01;
  EXPECT_NEAR(summarize_frames(frames).p95_ms, 10, 1e-9);
}

TEST(FrameStats, NoFramesGiveZeros) {
  const FrameStats s = summarize_frames({});
  EXPECT_EQ(s.frames, 0);
  EXPECT_EQ(s.mean_fps, 0);
  EXPECT_EQ(s.p95_ms, 0);
}

TEST(FrameStats, TheDescriptionIsOneLineWithTheNumbers) {
  const std::string text = describe_frames(summarize_frames(std::vector<double>(10, 0.02)));
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_NE(text.find("mean 50.0 fps"), std::string::npos) << text;
  EXPECT_NE(text.find("p5 50.0 fps"), std::string::npos) << text;
  EXPECT_NE(text.find("10 frames"), std::string::npos) << text;
}

}  // namespace
}  // namespace autocage::app
