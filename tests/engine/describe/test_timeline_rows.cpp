// The timeline's rows (which phrases, in what order) and where two KP
// sequences differ, on hand-built sequences whose answers are counted by hand.
#include <gtest/gtest.h>

#include <vector>

#include "engine/describe/kp_difference.h"
#include "engine/describe/timeline_rows.h"

namespace kpe {
namespace {

// Frames of classes: column `c`'s values given, every other column 0.
std::vector<int8_t> kp_frames(int64_t frames, const std::vector<std::pair<int, std::vector<int8_t>>>& columns) {
  std::vector<int8_t> kp(static_cast<size_t>(frames) * kNumPhrases, 0);
  for (const auto& [c, values] : columns)
    for (size_t f = 0; f < values.size(); ++f) kp[f * kNumPhrases + c] = values[f];
  return kp;
}

int first_of(const Catalog& catalog, PhraseType type, int skip = 0) {
  for (int c = 0; c < catalog.size(); ++c)
    if (catalog[c].type == type && skip-- == 0) return c;
  return -1;
}

TEST(TimelineRows, DifferencesAreTheFramesWhoseClassesDiffer) {
  const std::vector<int8_t> a = kp_frames(5, {{0, {1, 1, 0, -1, -1}}, {7, {1, 1, 1, 1, 1}}});
  const std::vector<int8_t> b = kp_frames(5, {{0, {1, 0, 0, 1, -1}}, {7, {1, 1, 1, 1, 1}}, {9, {0, 0, 0, 0, 1}}});
  const KpDifference d = kp_difference({a.data(), 5}, {b.data(), 5});
  EXPECT_EQ(d.compared_frames, 5);
  EXPECT_EQ(d.columns[0], (std::vector<FrameRange>{{1, 1}, {3, 3}}));
  EXPECT_TRUE(d.columns[7].empty());
  EXPECT_EQ(d.columns[9], (std::vector<FrameRange>{{4, 4}}));
  // Over the frames both have: b's last frame is not compared.
  EXPECT_EQ(kp_difference({a.data(), 5}, {b.data(), 4}).compared_frames, 4);
  EXPECT_TRUE(kp_difference({a.data(), 5}, {b.data(), 4}).columns[9].empty());
  // One range kept: it ends at frame 1, found at frame 2, and the comparison stops there.
  const KpDifference cut = kp_difference({a.data(), 5}, {b.data(), 5}, 1);
  EXPECT_EQ(cut.compared_frames, 3);
  EXPECT_EQ(cut.columns[0], (std::vector<FrameRange>{{1, 1}}));
  EXPECT_TRUE(cut.columns[9].empty());
}

TEST(TimelineRows, RowsAreTheAvailablePhrasesWithARunOfMinRunFrames) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  const int pp0 = first_of(catalog, PhraseType::pp), pp1 = first_of(catalog, PhraseType::pp, 1);
  const int pp2 = first_of(catalog, PhraseType::pp, 2), gvp = first_of(catalog, PhraseType::gvp);
  KpTimeline first, second;
  first.columns[pp0] = {{1, {0, 4}}};    // 5 frames: a row
  first.columns[pp1] = {{-1, {0, 3}}};   // 4 frames: not one
  second.columns[pp1] = {{1, {2, 7}}};   // but the second timeline's run makes it one
  first.columns[pp2] = {{1, {0, 9}}};    // unavailable
  first.columns[gvp] = {{-1, {3, 9}}};
  std::vector<uint8_t> available(kNumPhrases, 1);
  available[pp2] = 0;
  const KpTimeline* const one[] = {&first};
  const KpTimeline* const both[] = {&first, &second};
  std::vector<TimelineRowGroup> rows = timeline_rows(one, catalog, available, 5);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].type, PhraseType::pp);
  EXPECT_EQ(rows[0].columns, std::vector<int>{pp0});
  EXPECT_EQ(rows[1].type, PhraseType::gvp);
  rows = timeline_rows(both, catalog, available, 5);
  EXPECT_EQ(rows[0].columns, (std::vector<int>{pp0, pp1}));
  // min_run 0: every available phrase, with a run or not.
  EXPECT_EQ(timeline_rows(one, catalog, {}, 0).size(), static_cast<size_t>(kNumPhraseTypes));

  std::vector<double> key(kNumPhrases, 0.0);
  key[pp1] = 2.0;
  order_rows(rows, key);
  EXPECT_EQ(rows[0].columns, (std::vector<int>{pp1, pp0}));
  key[pp0] = 2.0;  // a tie keeps the order it had
  order_rows(rows, key);
  EXPECT_EQ(rows[0].columns, (std::vector<int>{pp1, pp0}));
}

TEST(TimelineRows, LargestRunAmplitudes) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  const int pp = first_of(catalog, PhraseType::pp), prpp = first_of(catalog, PhraseType::prpp);
  const int64_t frames = 12;
  // pp: +1 over frames 0-5 (changes 0.1 each: 0.6), -1 over 6-11 (-0.05 each: 0.3);
  // prpp: +1 over 0-4 (margins 0.2, 0.1, 0.3, 0.3, 0.3: 0.1), 0 at 5, +1 over
  // 6-9 (4 frames, too short at min_run 5), -1 over 10-11 (too short).
  const std::vector<int8_t> kp = kp_frames(frames, {{pp, {1, 1, 1, 1, 1, 1, -1, -1, -1, -1, -1, -1}},
                                                    {prpp, {1, 1, 1, 1, 1, 0, 1, 1, 1, 1, -1, -1}}});
  std::vector<float> indicators(static_cast<size_t>(frames) * kNumPhrases, 0.0f);
  const std::vector<float> pp_values{0.1f, 0.1f, 0.1f, 0.1f, 0.1f, 0.1f, -0.05f, -0.05f, -0.05f, -0.05f, -0.05f, -0.05f};
  const std::vector<float> prpp_values{0.2f, 0.1f, 0.3f, 0.3f, 0.3f, 0.0f, 0.9f, 0.9f, 0.9f, 0.9f, -0.9f, -0.9f};
  for (int64_t f = 0; f < frames; ++f) {
    indicators[f * kNumPhrases + pp] = pp_values[f];
    indicators[f * kNumPhrases + prpp] = prpp_values[f];
  }
  const std::vector<double> key = largest_run_amplitudes({kp.data(), frames}, indicators.data(), catalog, 5);
  EXPECT_NEAR(key[pp], 0.6, 1e-6);
  EXPECT_NEAR(key[prpp], 0.1, 1e-6);
  EXPECT_EQ(key[pp + 1], 0.0);
}

}  // namespace
}  // namespace kpe
