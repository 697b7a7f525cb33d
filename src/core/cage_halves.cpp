#include "core/cage_halves.h"

namespace autocage {

int collapse_in_halves(int most, const std::function<bool(int side)>& open,
                       const std::function<int(int side, StepCollapses& step)>& collapse) {
  if (most <= 0) return 0;
  const bool has[2] = {open(0), open(1)};
  StepCollapses step(most);
  int made[2] = {0, 0};
#pragma omp parallel for schedule(static, 1)
  for (int side = 0; side < 2; ++side) {
    if (has[side]) made[side] = collapse(side, step);
  }
  return made[0] + made[1];
}

}  // namespace autocage
