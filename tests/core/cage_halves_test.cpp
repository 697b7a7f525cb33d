#include "core/cage_halves.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>

#include "test_meshes.h"

namespace autocage {
namespace {

TEST(CageHalves, StopsLeaveTheJoinedCageSomeOfTheCollapses) {
  const Mesh cage = test::make_uv_sphere(Vec3(1, 2, 3), 2.0, 40);
  const int n = static_cast<int>(cage.F.size());
  const CageHalves h = split_in_halves(cage, kSplitBand);
  ASSERT_GT(h.inside[0], 0);
  ASSERT_GT(h.inside[1], 0);
  EXPECT_LE(h.inside[0] + h.inside[1], n);  // no face is in both halves
  for (int faces : {4, 100, n / 2, n - 2}) {
    const std::array<int, 2> stop = half_stops(h, n, faces);
    int removed = 0;
    for (int side = 0; side < 2; ++side) {
      EXPECT_LE(stop[side], n);
      EXPECT_GE(stop[side], faces);
      removed += n - stop[side];
    }
    // Together the halves remove no more than their part of what there is to remove.
    EXPECT_LE(removed, kSplitShare * (n - faces) + 1e-9);
    EXPECT_GE(removed, kSplitShare * (n - faces) * (h.inside[0] + h.inside[1]) / n - 2);
  }
}

TEST(CageHalves, CollapsesAreSharedBetweenTheOpenHalves) {
  for (int most : {1, 2, 7, 1 << 20}) {
    for (bool open0 : {false, true}) {
      for (bool open1 : {false, true}) {
        const std::array<int, 2> share = share_collapses(most, {open0, open1});
        EXPECT_EQ(share[0] + share[1], open0 || open1 ? most : 0);
        if (!open0) {
          EXPECT_EQ(share[0], 0);
        }
        if (!open1) {
          EXPECT_EQ(share[1], 0);
        }
        if (open0 && open1) {
          EXPECT_LE(std::abs(share[0] - share[1]), 1);
        }
      }
    }
  }
}

TEST(CageHalves, CollapsingInHalvesAsksEachOpenHalfForItsShare) {
  for (bool open0 : {false, true}) {
    for (bool open1 : {false, true}) {
      const bool open[2] = {open0, open1};
      int asked[2] = {0, 0}, calls[2] = {0, 0};
      // Each half makes one collapse fewer than it is asked for, but at least one.
      const int made = collapse_in_halves(
          9, [&](int side) { return open[side]; },
          [&](int side, int count) {
            ++calls[side];
            asked[side] = count;
            return std::max(1, count - 1);
          });
      const std::array<int, 2> share = share_collapses(9, {open0, open1});
      int expected = 0;
      for (int side = 0; side < 2; ++side) {
        EXPECT_EQ(calls[side], open[side] ? 1 : 0) << "side " << side;
        EXPECT_EQ(asked[side], open[side] ? share[side] : 0) << "side " << side;
        if (open[side]) expected += std::max(1, share[side] - 1);
      }
      EXPECT_EQ(made, expected);
    }
  }
}

}  // namespace
}  // namespace autocage
