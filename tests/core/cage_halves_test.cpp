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

TEST(CageHalves, AStepsCollapsesAreTakenOneAtATime) {
  StepCollapses step(2);
  EXPECT_TRUE(step.take());
  EXPECT_TRUE(step.take());
  EXPECT_FALSE(step.take());
  step.give_back();
  EXPECT_TRUE(step.take());
  EXPECT_FALSE(step.take());
  StepCollapses none(0);
  EXPECT_FALSE(none.take());
}

// Two halves with `left` collapses each to make, every other edge they try refused: together they
// make the step's count, or all they have, and a closed half is never asked.
TEST(CageHalves, CollapsingInHalvesMakesTheStepsCountBetweenTheOpenHalves) {
  for (int most : {1, 2, 9, 1000}) {
    for (bool open0 : {false, true}) {
      for (bool open1 : {false, true}) {
        const bool open[2] = {open0, open1};
        const int left[2] = {5, 40};
        int made_by[2] = {0, 0}, calls[2] = {0, 0};
        const int made = collapse_in_halves(
            most, [&](int side) { return open[side] && made_by[side] < left[side]; },
            [&](int side, StepCollapses& step) {
              ++calls[side];
              int made_here = 0;
              for (int tried = 0; made_by[side] < left[side] && step.take(); ++tried) {
                if (tried % 2 == 0) {
                  step.give_back();  // refused
                  continue;
                }
                ++made_by[side];
                ++made_here;
              }
              return made_here;
            });
        const int available = (open0 ? left[0] : 0) + (open1 ? left[1] : 0);
        EXPECT_EQ(made, std::min(most, available)) << most << " " << open0 << open1;
        EXPECT_EQ(made, made_by[0] + made_by[1]);
        for (int side = 0; side < 2; ++side) {
          EXPECT_EQ(calls[side], open[side] ? 1 : 0) << "side " << side;
        }
      }
    }
  }
}

}  // namespace
}  // namespace autocage
