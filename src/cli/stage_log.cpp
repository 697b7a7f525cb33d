#include "cli/stage_log.h"

#include <unistd.h>

#include <cstdio>

#include "core/report.h"

namespace autocage::cli {

StageLog::StageLog(const Pipeline& pipeline, bool verbose)
    : pipeline_(&pipeline), verbose_(verbose), tty_(isatty(fileno(stderr))) {}

void StageLog::print_finished(bool all) {
  const std::vector<StageRecord> records = stage_records(*pipeline_, pipeline_->cursor());
  const size_t finished = all ? records.size() : records.size() - 1;
  for (; printed_ < finished; ++printed_) {
    if (progress_shown_) std::fprintf(stderr, "\r\033[K");
    progress_shown_ = false;
    const StageRecord& r = records[printed_];
    if (r.stage == Stage::Model) {
      std::fprintf(stderr, "%s (%.3f s: validation %.3f s, BVH %.3f s)\n", r.summary.c_str(),
                   r.seconds, pipeline_->validation_seconds(), pipeline_->bvh_seconds());
    } else {
      std::fprintf(stderr, "%s (%.3f s)\n", r.summary.c_str(), r.seconds);
    }
  }
}

void StageLog::step(const StepReport& r) {
  if (r.stage != current_) print_finished(false);
  current_ = r.stage;
  const bool multi_step =
      r.stage == Stage::Contract || r.stage == Stage::Decimate || r.stage == Stage::Settle;
  if (verbose_ && multi_step) {
    std::fprintf(stderr, "  %s (%.3f s)\n", r.summary.c_str(), r.seconds);
  } else if (tty_ && multi_step) {
    std::fprintf(stderr, "\r\033[K%s", r.summary.c_str());
    progress_shown_ = true;
  }
}

}  // namespace autocage::cli
