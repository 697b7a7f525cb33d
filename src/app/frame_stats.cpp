// Frame-rate arithmetic. A mean hides the stutters a viewer is judged by, so the summary also
// gives the 95th-percentile frame time (nearest rank) and the rate it stands for, the "5th
// percentile" fps that 95% of the frames reach.
#include "app/frame_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace autocage::app {

void record_frame(FrameHistory& history, double seconds) {
  history.seconds[history.next] = seconds;
  history.next = (history.next + 1) % kFrameHistory;
  history.count = std::min(history.count + 1, kFrameHistory);
}

std::vector<double> recent_frames(const FrameHistory& history) {
  std::vector<double> out;
  out.reserve(history.count);
  const size_t first = (history.next + kFrameHistory - history.count) % kFrameHistory;
  for (size_t i = 0; i < history.count; ++i) {
    out.push_back(history.seconds[(first + i) % kFrameHistory]);
  }
  return out;
}

FrameStats summarize_frames(std::vector<double> seconds) {
  FrameStats stats;
  if (seconds.empty()) return stats;
  stats.frames = static_cast<int>(seconds.size());
  const double total = std::accumulate(seconds.begin(), seconds.end(), 0.0);
  std::sort(seconds.begin(), seconds.end());
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(seconds.size())));
  const double p95 = seconds[std::max<size_t>(rank, 1) - 1];
  stats.mean_ms = 1000 * total / static_cast<double>(seconds.size());
  stats.mean_fps = total > 0 ? static_cast<double>(seconds.size()) / total : 0;
  stats.p95_ms = 1000 * p95;
  stats.p5_fps = p95 > 0 ? 1 / p95 : 0;
  stats.max_ms = 1000 * seconds.back();
  return stats;
}

std::string describe_frames(const FrameStats& s) {
  char text[200];
  std::snprintf(text, sizeof text,
                "mean %.1f fps (%.1f ms), p5 %.1f fps (95th-percentile frame %.1f ms), slowest "
                "%.1f ms, %d frames",
                s.mean_fps, s.mean_ms, s.p5_fps, s.p95_ms, s.max_ms, s.frames);
  return text;
}

}  // namespace autocage::app
