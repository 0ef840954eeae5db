// Batch planning: whole sequences packed under the budget, and sequences
// longer than a batch split into pieces that cover every frame once, in
// order, with a halo only where a split is.
#include <gtest/gtest.h>

#include <vector>

#include "host/pipeline/batch_plan.h"

namespace kpe {
namespace {

// Replays the batches frame by frame: every KP frame of every sequence must
// come exactly once, in order, and no batch may exceed the budget.
void expect_covers(const std::vector<int64_t>& lengths, const std::vector<SequenceRange>& batches,
                   int64_t budget) {
  int64_t n = 0, pos = 0;  // the next frame expected: frame pos of sequence n
  for (const SequenceRange& b : batches) {
    EXPECT_LE(b.frames, budget);
    ASSERT_EQ(b.first, n);
    EXPECT_EQ(b.split_before, pos > 0);
    EXPECT_EQ(b.begin, pos);
    int64_t frames = 0;
    for (int64_t s = b.first; s < b.first + b.count; ++s) {
      const int64_t from = s == b.first ? b.begin : 0;
      const int64_t to = s == b.first + b.count - 1 ? b.end : lengths[s];
      ASSERT_LT(from, to) << "empty piece of sequence " << s;
      frames += to - from;
    }
    EXPECT_EQ(frames, b.frames);
    EXPECT_EQ(b.split_after, b.end < lengths[b.first + b.count - 1]);
    n = b.first + b.count - 1;
    pos = b.end;
    if (pos == lengths[n]) ++n, pos = 0;
  }
  EXPECT_EQ(n, static_cast<int64_t>(lengths.size()));
  EXPECT_EQ(pos, 0);
}

TEST(BatchPlan, WholeSequencesPackUnderTheBudget) {
  const std::vector<int64_t> lengths{3, 4, 2, 9, 1};
  const std::vector<SequenceRange> batches = plan_batches(lengths, 7);
  // 3 + 4; 2 (2 + 9 > 7); 9 > 7, a batch of its own, not split; 1.
  ASSERT_EQ(batches.size(), 4u);
  EXPECT_EQ(batches[0].first, 0);
  EXPECT_EQ(batches[0].count, 2);
  EXPECT_EQ(batches[0].frames, 7);
  EXPECT_EQ(batches[1].first, 2);
  EXPECT_EQ(batches[2].first, 3);
  EXPECT_EQ(batches[2].count, 1);
  EXPECT_EQ(batches[2].frames, 9);
  EXPECT_EQ(batches[2].end, 9);
  EXPECT_FALSE(batches[2].split_before || batches[2].split_after);
  EXPECT_EQ(batches[3].first, 4);
}

TEST(BatchPlan, LongSequencesAreSplitIntoPiecesOfTheBudget) {
  const std::vector<int64_t> lengths{3, 20, 2, 5};
  const std::vector<SequenceRange> batches = plan_split_batches(lengths, 7);
  expect_covers(lengths, batches, 7);
  // 3 + the first 4 of 20; 7; 7; the last 2 of 20 + 2; then 5, which fits
  // an empty batch and so is not split.
  ASSERT_EQ(batches.size(), 5u);
  EXPECT_EQ(batches[0].count, 2);
  EXPECT_EQ(batches[0].end, 4);
  EXPECT_TRUE(batches[0].split_after);
  EXPECT_EQ(batches[1].begin, 4);
  EXPECT_EQ(batches[1].end, 11);
  EXPECT_EQ(batches[1].halo_before() + batches[1].halo_after(), 2);
  EXPECT_EQ(batches[3].begin, 18);
  EXPECT_EQ(batches[3].count, 2);
  EXPECT_FALSE(batches[3].split_after);
  EXPECT_EQ(batches[4].first, 3);
  EXPECT_EQ(batches[4].frames, 5);
}

TEST(BatchPlan, EveryBudgetCoversEveryFrameOnce) {
  const std::vector<int64_t> lengths{2, 17, 5, 64, 2, 3, 31};
  for (int64_t budget : {1, 2, 3, 5, 16, 17, 63, 64, 65, 200})
    expect_covers(lengths, plan_split_batches(lengths, budget), budget);
}

TEST(BatchPlan, OwnRowsDropTheHalos) {
  SequenceRange range{4, 3, 10, true, true, 6, 2};
  const std::vector<int64_t> read{0, 5, 9, 12};  // 4 + 1 halo, 4, 2 + 1 halo
  EXPECT_EQ(offsets_without_halos(range, read), (std::vector<int64_t>{0, 4, 8, 10}));
}

TEST(BatchPlan, TheChunkCacheTakesAtMostHalfTheMemory) {
  EXPECT_EQ(batch_memory(100, 0), 100);
  EXPECT_EQ(batch_memory(100, 30), 70);
  EXPECT_EQ(batch_memory(100, 50), 50);
  EXPECT_EQ(batch_memory(100, 400), 50);  // chunks beyond the budget: batches keep half
}

}  // namespace
}  // namespace kpe
