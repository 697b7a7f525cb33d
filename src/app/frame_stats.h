// Frame times: a ring of the last frames for the on-screen rate, and the summary a script's
// measure-fps prints. No window needed, so the tests check the arithmetic directly.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace autocage::app {

/// The last kFrameHistory frame intervals (seconds from one frame's start to the next's).
constexpr size_t kFrameHistory = 120;
struct FrameHistory {
  std::array<double, kFrameHistory> seconds{};
  size_t count = 0;  // how many are valid (at most kFrameHistory)
  size_t next = 0;   // where the next one goes
};

struct FrameStats {
  int frames = 0;
  double mean_fps = 0;  // frames / total time (not the mean of the per-frame rates)
  double mean_ms = 0;   // mean frame time
  double p95_ms = 0;    // 95% of the frames took at most this long...
  double p5_fps = 0;    // ...so 95% of them ran at least this fast (1000 / p95_ms)
  double max_ms = 0;    // the slowest frame
};

void record_frame(FrameHistory& history, double seconds);
/// The valid intervals, oldest first.
std::vector<double> recent_frames(const FrameHistory& history);

/// Summarises frame intervals (seconds); all zero for an empty list. The 95th percentile is the
/// nearest-rank one: the smallest interval that at least 95% of the frames do not exceed.
FrameStats summarize_frames(std::vector<double> seconds);

/// "mean 45.3 fps (22.1 ms), p5 38.2 fps (95th-percentile frame 26.2 ms), slowest 31.0 ms, 300
/// frames": one line for the console and the status line.
std::string describe_frames(const FrameStats& stats);

}  // namespace autocage::app
