// generate's progress on stderr: one line per stage of a pipeline when the stage ends, with -v one
// per step of the stages made of several (contraction and settle iterations, batches of
// collapses), and on a terminal a progress line meanwhile.
#pragma once

#include "core/pipeline.h"

namespace autocage::cli {

class StageLog {
 public:
  StageLog(const Pipeline& pipeline, bool verbose);
  /// After each step of the pipeline: prints the stages that have ended.
  void step(const StepReport& report);
  /// After the run: prints the stages not printed yet.
  void finish() { print_finished(true); }

 private:
  void print_finished(bool all);

  const Pipeline* pipeline_;
  bool verbose_, tty_;
  size_t printed_ = 0;  // stages printed so far
  bool progress_shown_ = false;
  Stage current_ = Stage::Model;
};

}  // namespace autocage::cli
