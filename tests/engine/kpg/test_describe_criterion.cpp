// Descriptions under the amplitude criteria on hand-built KP and indicators
// whose run amplitudes are known: which runs are described, their amplitude
// and salience, the order they lead a sentence in, adaptive's raise; the
// same in pieces; frames moved to a source rate; the rows a timeline draws.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/describe/motion_description.h"
#include "engine/describe/salient_rows.h"

namespace kpe {
namespace {

// Columns: 2 pp left wrist ud, 5 pp right wrist ud, 115 prpp left wrist /
// right wrist rl, 381 lap left arm.
constexpr int kUp = 2, kRightUp = 5, kRel = 115, kArm = 381;

// Classes taken from the indicators with the extraction threshold, as the
// extractor gives them.
struct Motion {
  int64_t frames;
  std::vector<float> indicators;
  std::vector<int8_t> kp;
  explicit Motion(int64_t f) : frames(f), indicators(f * kNumPhrases, 0.0f), kp(f * kNumPhrases, 0) {}
  // `per_frame` on frames [first, first + count).
  void set(int column, int64_t first, int64_t count, float per_frame) {
    for (int64_t i = first; i < first + count; ++i) {
      indicators[i * kNumPhrases + column] = per_frame;
      kp[i * kNumPhrases + column] = std::fabs(per_frame) < 1e-4f ? 0 : per_frame > 0 ? 1 : -1;
    }
  }
  KpSequence seq() const { return {kp.data(), frames}; }
};

const Catalog& paper() { return Catalog::get(Profile::paper); }

CriterionSettings settings(Criterion c) { return {c, 5, {}}; }

// Height 1.25 m: pp's minimum 0.08 * 1.25 = 0.1 m, prpp's margin 0.1 m,
// lap's 0.43 rad.
constexpr double kHeight = 1.25;

TEST(DescribeCriterion, AmplitudeKeepsTheRunsLargeEnough) {
  Motion m(60);
  m.set(kUp, 0, 10, 0.02f);        // 0.2 m up in 10 frames: 2x pp's minimum
  m.set(kRightUp, 0, 10, 0.005f);  // 0.05 m: too small
  m.set(kArm, 20, 8, -0.1f);       // bends 0.8 rad: 1.86x lap's minimum
  m.set(kRel, 0, 60, 0.05f);       // holds by 5 cm all along: under the 10 cm margin
  m.set(kRel, 25, 10, 0.3f);       // then by 30 cm for 10 frames: a margin run, 3x
  const MotionDescription sign =
      describe_motion(m.seq(), paper(), {}, m.indicators.data(), settings(Criterion::sign), kHeight, 1e-4);
  ASSERT_EQ(sign.runs.size(), 4u);  // the relation's one sign run
  const MotionDescription d =
      describe_motion(m.seq(), paper(), {}, m.indicators.data(), settings(Criterion::amplitude), kHeight, 1e-4);
  EXPECT_EQ(d.criterion, Criterion::amplitude);
  EXPECT_DOUBLE_EQ(d.min_amplitude[static_cast<int>(PhraseType::pp)], 0.08 * kHeight);
  ASSERT_EQ(d.runs.size(), 3u);
  EXPECT_EQ(d.runs[0].column, kUp);
  EXPECT_NEAR(d.runs[0].amplitude, 0.2, 1e-6);
  EXPECT_NEAR(d.runs[0].salience, 2.0, 1e-5);
  EXPECT_EQ(d.runs[1].column, kArm);
  EXPECT_EQ(d.runs[1].sign, -1);
  EXPECT_NEAR(d.runs[1].amplitude, 0.8, 1e-6);
  EXPECT_NEAR(d.runs[1].salience, 0.8 / 0.43, 1e-5);
  EXPECT_EQ(d.runs[2].column, kRel);
  EXPECT_EQ(d.runs[2].frames, (FrameRange{25, 34}));
  EXPECT_NEAR(d.runs[2].amplitude, 0.3, 1e-6);
  // One span (all start within a second): motion first, the larger
  // salience first, then the relation.
  ASSERT_EQ(d.spans.size(), 1u);
  ASSERT_EQ(d.spans[0].phrases.size(), 3u);
  EXPECT_EQ(d.spans[0].phrases[0].text, "left wrist moves upwards");
  EXPECT_EQ(d.spans[0].phrases[1].text, "left arm bends");
  EXPECT_EQ(d.spans[0].phrases[2].text, "left wrist is at the right of right wrist");
  // Under sign the order is the old one: longer first (the relation is
  // last as a relation).
  EXPECT_EQ(sign.spans[0].phrases[0].text, "left wrist moves upwards");
  EXPECT_EQ(sign.spans[0].phrases[1].text, "right wrist moves upwards");
}

// A longer, smaller motion comes after a shorter, larger one under
// amplitude, before it under sign.
TEST(DescribeCriterion, SalienceLeadsUnderAmplitudeOnly) {
  Motion m(40);
  m.set(kUp, 0, 20, 0.0075f);   // 0.15 m in 20 frames: 1.5x
  m.set(kRightUp, 2, 6, 0.05f);  // 0.3 m in 6 frames: 3x
  const auto lead = [&](Criterion c) {
    return describe_motion(m.seq(), paper(), {}, m.indicators.data(), settings(c), kHeight, 1e-4)
        .spans.at(0)
        .phrases.at(0)
        .text;
  };
  EXPECT_EQ(lead(Criterion::sign), "left wrist moves upwards");
  EXPECT_EQ(lead(Criterion::amplitude), "right wrist moves upwards");
}

// Adaptive: a quarter of the sequence's largest pp amplitude (0.6 m) is
// 0.15 m, above pp's minimum (0.1 m): the minimum is raised to it. A motion
// whose quarter is below the minimum keeps the minimum (never lowered).
TEST(DescribeCriterion, AdaptiveRaisesToAShareOfTheIntensity) {
  Motion m(60);
  m.set(kUp, 0, 10, 0.06f);          // 0.6 m
  m.set(kRightUp, 0, 10, 0.02f);     // 0.2 m: counts under both
  m.set(kRightUp, 20, 10, -0.012f);  // 0.12 m: under amplitude only
  const MotionDescription a =
      describe_motion(m.seq(), paper(), {}, m.indicators.data(), settings(Criterion::adaptive), kHeight, 1e-4);
  EXPECT_NEAR(a.min_amplitude[static_cast<int>(PhraseType::pp)], 0.15, 1e-6);
  ASSERT_EQ(a.runs.size(), 2u);
  EXPECT_EQ(a.runs[1].column, kRightUp);
  EXPECT_NEAR(a.runs[1].salience, 0.2 / 0.15, 1e-5);
  const MotionDescription amplitude =
      describe_motion(m.seq(), paper(), {}, m.indicators.data(), settings(Criterion::amplitude), kHeight, 1e-4);
  EXPECT_EQ(amplitude.runs.size(), 3u);
  Motion still(60);
  still.set(kUp, 0, 10, 0.012f);  // 0.12 m: a quarter is 0.03 m
  const MotionDescription s =
      describe_motion(still.seq(), paper(), {}, still.indicators.data(), settings(Criterion::adaptive), kHeight, 1e-4);
  EXPECT_NEAR(s.min_amplitude[static_cast<int>(PhraseType::pp)], 0.1, 1e-6);
  EXPECT_EQ(s.runs.size(), 1u);
}

// Fed in random pieces, the collector gives the description of the whole
// under each criterion (amplitudes to the bit).
TEST(DescribeCriterion, PiecesGiveTheWhole) {
  std::mt19937 rng(5);
  for (Criterion c : {Criterion::amplitude, Criterion::adaptive}) {
    for (int trial = 0; trial < 10; ++trial) {
      Motion m(300);
      for (int column : {kUp, kRightUp, kRel, kArm}) {
        for (int64_t f = 0; f < m.frames;) {
          const int64_t n = std::min<int64_t>(m.frames - f, 1 + rng() % 25);
          m.set(column, f, n, std::uniform_real_distribution<float>(-0.06f, 0.06f)(rng));
          f += n;
        }
      }
      PhraseRunCollector collector(paper(), {}, settings(c), kHeight, 1e-4);
      for (int64_t f = 0; f < m.frames;) {
        const int64_t n = std::min<int64_t>(m.frames - f, 1 + rng() % 20);
        collector.add({m.kp.data() + f * kNumPhrases, n}, m.indicators.data() + f * kNumPhrases, f);
        f += n;
      }
      const MotionDescription split = collector.finish(m.frames, 30.0);
      const MotionDescription whole =
          describe_motion(m.seq(), paper(), {}, m.indicators.data(), settings(c), kHeight, 1e-4);
      EXPECT_GT(whole.runs.size(), 3u);
      EXPECT_TRUE(split.runs == whole.runs) << "criterion " << criterion_id(c) << " trial " << trial;
      EXPECT_EQ(description_text(split), description_text(whole));
    }
  }
}

// 30 fps frames moved to 20 fps: [a, b] covers a/30 .. (b+1)/30 s, so
// floor(a * 2/3) .. ceil((b + 1) * 2/3) - 1.
TEST(DescribeCriterion, FramesInTheSourceRate) {
  Motion m(45);  // 1.5 s: 30 frames at 20 fps
  m.set(kUp, 0, 10, 0.02f);
  m.set(kArm, 31, 14, 0.05f);
  MotionDescription d =
      describe_motion(m.seq(), paper(), {}, m.indicators.data(), settings(Criterion::amplitude), kHeight, 1e-4);
  to_source_rate(d, 30.0, 20.0, 30);
  EXPECT_EQ(d.frames, 30);
  EXPECT_EQ(d.fps, 20.0);
  ASSERT_EQ(d.runs.size(), 2u);
  EXPECT_EQ(d.runs[0].frames, (FrameRange{0, 6}));    // 0..ceil(20/3)-1
  EXPECT_EQ(d.runs[1].frames, (FrameRange{20, 29}));  // floor(62/3)..ceil(30)-1
  EXPECT_EQ(description_text(d),
            "0.00-0.35 s (frames 0-6): left wrist moves upwards\n1.00-1.50 s (frames 20-29): left arm unbends\n");
}

TEST(DescribeCriterion, TimelineRowsByTypeAndSalience) {
  MotionDescription d;
  const auto run = [](int column, double salience) {
    PhraseRun r;
    r.column = column;
    r.salience = salience;
    return r;
  };
  d.runs = {run(kUp, 1.5), run(kRel, 4.0), run(kArm, 2.0), run(kUp, 3.0), run(kRightUp, 1.2)};
  const std::vector<PhraseType> any, pp_lap{PhraseType::pp, PhraseType::lap};
  EXPECT_EQ(salient_rows(d, any, 0, true, paper()), (std::vector<int>{kRel, kUp, kArm, kRightUp}));
  EXPECT_EQ(salient_rows(d, pp_lap, 2, true, paper()), (std::vector<int>{kUp, kArm}));
  EXPECT_EQ(salient_rows(d, any, 3, false, paper()), (std::vector<int>{kUp, kRel, kArm}));
}

}  // namespace
}  // namespace kpe
