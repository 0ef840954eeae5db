// Dispatch planning and batch planning, against hand-worked layouts.
#include <gtest/gtest.h>

#include "host/pipeline/batch_plan.h"
#include "host/extract/dispatch_plan.h"

namespace kpe {
namespace {

TEST(DispatchPlan, WholeSequencesShareOneContiguousInput) {
  const std::vector<int64_t> offsets{0, 3, 5, 9};
  const auto d = plan_dispatches(offsets, 100);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].out_frames, 9);
  EXPECT_EQ(d[0].in_frames, 9);
  ASSERT_EQ(d[0].inputs.size(), 1u);
  EXPECT_EQ(d[0].inputs[0].first, 0);
  EXPECT_EQ(d[0].inputs[0].count, 9);
  const uint32_t S = kFrameStartsSequence, E = kFrameEndsSequence;
  EXPECT_EQ(d[0].frame_info, (std::vector<uint32_t>{0 | S, 1, 2 | E, 3 | S, 4 | E, 5 | S, 6, 7, 8 | E}));
}

TEST(DispatchPlan, LongSequenceGetsHaloFrames) {
  // One sequence of 10 frames in dispatches of 4: outputs 0-3, 4-7, 8-9.
  const std::vector<int64_t> offsets{0, 10};
  const auto d = plan_dispatches(offsets, 4);
  ASSERT_EQ(d.size(), 3u);
  const uint32_t S = kFrameStartsSequence, E = kFrameEndsSequence;
  EXPECT_EQ(d[0].inputs[0].first, 0);
  EXPECT_EQ(d[0].inputs[0].count, 5);  // frames 0-4: frame 4 is the halo after
  EXPECT_EQ(d[0].frame_info, (std::vector<uint32_t>{0 | S, 1, 2, 3}));
  EXPECT_EQ(d[1].inputs[0].first, 3);
  EXPECT_EQ(d[1].inputs[0].count, 6);  // frames 3-8: halos on both sides
  EXPECT_EQ(d[1].frame_info, (std::vector<uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(d[1].out_first, 4);
  EXPECT_EQ(d[2].inputs[0].first, 7);
  EXPECT_EQ(d[2].inputs[0].count, 3);  // frames 7-9
  EXPECT_EQ(d[2].frame_info, (std::vector<uint32_t>{1, 2 | E}));
  EXPECT_EQ(d[2].out_frames, 2);
}

TEST(DispatchPlan, SequenceStartingMidDispatchIsCutAtTheEnd) {
  // Sequences of 3 and 4 frames in dispatches of 5.
  const std::vector<int64_t> offsets{0, 3, 7};
  const auto d = plan_dispatches(offsets, 5);
  ASSERT_EQ(d.size(), 2u);
  const uint32_t S = kFrameStartsSequence, E = kFrameEndsSequence;
  EXPECT_EQ(d[0].in_frames, 6);  // 3 + 2 + 1 halo
  EXPECT_EQ(d[0].frame_info, (std::vector<uint32_t>{0 | S, 1, 2 | E, 3 | S, 4}));
  EXPECT_EQ(d[1].inputs[0].first, 4);
  EXPECT_EQ(d[1].frame_info, (std::vector<uint32_t>{1, 2 | E}));
  EXPECT_EQ(d[1].out_frames, 2);
}

TEST(BatchPlan, PacksWholeSequencesUnderTheBudget) {
  const std::vector<int64_t> frames{5, 5, 5, 20, 1, 1};
  const auto b = plan_batches(frames, 10);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0].first, 0);
  EXPECT_EQ(b[0].count, 2);
  EXPECT_EQ(b[1].count, 1);
  EXPECT_EQ(b[2].frames, 20);  // longer than the budget: alone
  EXPECT_EQ(b[3].first, 4);
  EXPECT_EQ(b[3].frames, 2);
}

}  // namespace
}  // namespace kpe
