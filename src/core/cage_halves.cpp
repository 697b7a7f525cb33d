#include "core/cage_halves.h"

namespace autocage {

int collapse_in_halves(int most, const std::function<bool(int side)>& open,
                       const std::function<int(int side, int count)>& collapse) {
  // A half may run out of edges without a collapse while the other still has some: then the
  // other goes on.
  int total = 0;
  while (total == 0 && (open(0) || open(1))) {
    const std::array<int, 2> share = share_collapses(most, {open(0), open(1)});
    int made[2] = {0, 0};
#pragma omp parallel for schedule(static, 1)
    for (int side = 0; side < 2; ++side) {
      if (share[side] > 0) made[side] = collapse(side, share[side]);
    }
    total = made[0] + made[1];
  }
  return total;
}

}  // namespace autocage
