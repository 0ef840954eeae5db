// Run amplitudes and the criteria on hand-built indicator streams: the
// total change of a differenced run, the margin of a relation's run taken
// with a margin, runs fed in pieces; with minimums 0 the amplitude
// criterion keeps exactly the runs of phrase_runs (random KP); the standing
// height of a hand-built pose; the option parsers' errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/phrase_runs.h"
#include "engine/kpg/run_amplitude.h"
#include "tests/support/standing_pose.h"

namespace kpe {
namespace {

// Every run of one column's stream, fed frame by frame.
std::vector<AmplitudeRun> runs_of(PhraseType type, double margin, const std::vector<int8_t>& kp,
                                  const std::vector<float>& indicator) {
  AmplitudeRunTracker tracker(type, margin);
  std::vector<AmplitudeRun> out;
  for (size_t f = 0; f < kp.size(); ++f)
    if (auto run = tracker.feed(static_cast<int64_t>(f), kp[f], indicator[f])) out.push_back(*run);
  if (auto run = tracker.finish(static_cast<int64_t>(kp.size()))) out.push_back(*run);
  return out;
}

TEST(RunAmplitude, DifferencedRunsSumTheirChanges) {
  // classes 0 + + + 0 - - 0 and changes 0 0.1 0.2 0.3 0 -0.05 -0.05 0
  const std::vector<int8_t> kp{0, 1, 1, 1, 0, -1, -1, 0};
  const std::vector<float> ind{0.0f, 0.1f, 0.2f, 0.3f, 0.0f, -0.05f, -0.05f, 0.0f};
  for (PhraseType t : {PhraseType::pp, PhraseType::pdp, PhraseType::lap, PhraseType::gvp}) {
    const auto runs = runs_of(t, 1e-4, kp, ind);
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].sign, 1);
    EXPECT_EQ(runs[0].frames, (FrameRange{1, 3}));
    EXPECT_NEAR(runs[0].amplitude, 0.6, 1e-6);
    EXPECT_EQ(runs[1].sign, -1);
    EXPECT_EQ(runs[1].frames, (FrameRange{5, 6}));
    EXPECT_NEAR(runs[1].amplitude, 0.1, 1e-6);
  }
}

TEST(RunAmplitude, ALiteralSumOfTheIndicators) {
  // The amplitude sums the indicators as extraction writes them: frame 0 of
  // pp, pdp and lap holds frame 1's change, the last frame of gvp the
  // velocity of the one before, and both are counted (the definition every
  // consumer shares; a run touching an end overstates by one step).
  for (PhraseType t : {PhraseType::pp, PhraseType::pdp, PhraseType::lap})
    EXPECT_NEAR(runs_of(t, 1e-4, {1, 1, 1, 1}, {0.1f, 0.1f, 0.2f, 0.3f})[0].amplitude, 0.7, 1e-6);
  EXPECT_NEAR(runs_of(PhraseType::gvp, 1e-4, {1, 1, 1, 1}, {0.1f, 0.2f, 0.3f, 0.3f})[0].amplitude, 0.9, 1e-6);
}

TEST(RunAmplitude, MarginZeroGivesTheClassesRuns) {
  // A class taken in double from 1.00000001e-4 whose float indicator is
  // below 1e-4: the run is KP's.
  const float below = static_cast<float>(1.00000001e-4);
  ASSERT_LT(static_cast<double>(below), 1e-4);
  const auto runs = runs_of(PhraseType::prpp, 0.0, {1, 1, 1, 0}, {0.5f, below, 0.2f, 0.0f});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0], (AmplitudeRun{1, {0, 2}, below}));
}

TEST(RunAmplitude, RunsTileTheSignedFramesWithTheirSums) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<int8_t> kp(200);
  std::vector<float> ind(200);
  for (size_t f = 0; f < kp.size(); ++f) {
    ind[f] = u(rng) + (f / 20 % 2 ? 0.6f : -0.6f);  // long stretches of one sign, some noise
    kp[f] = static_cast<int8_t>((ind[f] > 0) - (ind[f] < 0));
  }
  // The runs tile the nonzero frames, maximal, with a brute-force sum.
  const auto runs = runs_of(PhraseType::pp, 1e-4, kp, ind);
  int64_t next = 0;
  for (const AmplitudeRun& r : runs) {
    for (; next < r.frames.first; ++next) EXPECT_EQ(kp[next], 0);
    double sum = 0;
    for (int64_t f = r.frames.first; f <= r.frames.last; ++f) {
      EXPECT_EQ(kp[f], r.sign);
      sum += ind[f];
    }
    EXPECT_NEAR(r.amplitude, std::fabs(sum), 1e-9);
    if (r.frames.last + 1 < static_cast<int64_t>(kp.size())) {
      EXPECT_NE(kp[r.frames.last + 1], r.sign);
    }
    next = r.frames.last + 1;
  }
}

TEST(RunAmplitude, NoRunOfSignZeroAndNoneForNoFrames) {
  AmplitudeRunTracker tracker(PhraseType::pp, 1e-4);
  EXPECT_FALSE(tracker.finish(0));
  EXPECT_FALSE(tracker.feed(0, 0, 0.0f));
  EXPECT_FALSE(tracker.feed(1, 0, 0.0f));
  EXPECT_FALSE(tracker.finish(2));
}

// With every minimum 0, the amplitude criterion keeps exactly the runs of
// at least m frames of phrase_runs, of both signs, for both kinds of column
// (the relation's indicator agreeing with its class, as extraction makes it).
TEST(AmplitudeCriterion, MinimumsZeroKeepThePapersRuns) {
  constexpr int m = 5;
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> cls(-1, 1), stay(0, 3);
  std::uniform_real_distribution<float> size(2e-4f, 1.0f);
  CriterionSettings settings{Criterion::amplitude, m, {}};
  for (auto& v : settings.min_amplitude) v = 0.0;
  const PerType minimum = min_amplitudes(settings, 1.7);
  for (double v : minimum) EXPECT_EQ(v, 0.0);
  const PerType intensity{};
  for (int trial = 0; trial < 50; ++trial) {
    const int64_t frames = 1 + trial * 7;
    std::vector<int8_t> kp(static_cast<size_t>(frames) * kNumPhrases, 0);
    constexpr int kPp = 2, kPrpp = 100;  // pp:left_wrist:ud and a prpp column
    std::vector<float> ind(kp.size(), 0.0f);
    for (int column : {kPp, kPrpp}) {
      int8_t c = 0;
      for (int64_t f = 0; f < frames; ++f) {
        if (stay(rng) == 0) c = static_cast<int8_t>(cls(rng));  // runs of a few frames
        kp[f * kNumPhrases + column] = c;
        ind[f * kNumPhrases + column] = c * size(rng);
      }
    }
    const KpSequence seq{kp.data(), frames};
    for (auto [column, type] : {std::pair{kPp, PhraseType::pp}, std::pair{kPrpp, PhraseType::prpp}}) {
      AmplitudeRunTracker tracker(type, relation_margin(type, settings, minimum, 1e-4));
      std::vector<FrameRange> kept[2];  // -1, +1
      auto keep = [&](const std::optional<AmplitudeRun>& r) {
        if (r && run_counts(*r, type, settings, minimum, intensity)) kept[r->sign > 0].push_back(r->frames);
      };
      for (int64_t f = 0; f < frames; ++f) keep(tracker.feed(f, seq.at(f, column), ind[f * kNumPhrases + column]));
      keep(tracker.finish(frames));
      EXPECT_EQ(kept[1], phrase_runs(seq, column, 1, m)) << "trial " << trial << " column " << column;
      EXPECT_EQ(kept[0], phrase_runs(seq, column, -1, m)) << "trial " << trial << " column " << column;
    }
  }
}

TEST(AmplitudeCriterion, MinimumsScaleWithHeightButNotRadians) {
  CriterionSettings settings{Criterion::amplitude, 5, {}};
  const PerType& d = default_min_amplitude_per_height();
  const PerType a = min_amplitudes(settings, 2.0);
  EXPECT_DOUBLE_EQ(a[static_cast<int>(PhraseType::pp)], 2.0 * d[static_cast<int>(PhraseType::pp)]);
  EXPECT_DOUBLE_EQ(a[static_cast<int>(PhraseType::gvp)], 2.0 * d[static_cast<int>(PhraseType::gvp)]);
  EXPECT_DOUBLE_EQ(a[static_cast<int>(PhraseType::lap)], d[static_cast<int>(PhraseType::lap)]);
  parse_min_amplitude("pp=0.25", settings);  // physical units, for every body
  EXPECT_DOUBLE_EQ(min_amplitudes(settings, 2.0)[static_cast<int>(PhraseType::pp)], 0.25);
  settings.criterion = Criterion::sign;
  for (double v : min_amplitudes(settings, 2.0)) EXPECT_EQ(v, 0.0);
}

TEST(AmplitudeCriterion, RunCountsUnderEachCriterion) {
  CriterionSettings s{Criterion::sign, 5, {}};
  PerType minimum{};
  minimum[static_cast<int>(PhraseType::pp)] = 0.06;
  minimum[static_cast<int>(PhraseType::prpp)] = 0.03;
  PerType intensity{};
  intensity[static_cast<int>(PhraseType::pp)] = 0.8;  // a busy motion
  const AmplitudeRun small{1, {0, 9}, 0.05}, medium{1, {0, 9}, 0.1}, big{1, {0, 9}, 0.3}, brief{1, {0, 3}, 1.0};
  EXPECT_TRUE(run_counts(small, PhraseType::pp, s, minimum, intensity));
  EXPECT_FALSE(run_counts(brief, PhraseType::pp, s, minimum, intensity));  // 4 frames
  s.criterion = Criterion::amplitude;
  EXPECT_FALSE(run_counts(small, PhraseType::pp, s, minimum, intensity));
  EXPECT_TRUE(run_counts(medium, PhraseType::pp, s, minimum, intensity));
  EXPECT_FALSE(run_counts(brief, PhraseType::pp, s, minimum, intensity));
  s.criterion = Criterion::adaptive;  // 0.25 * 0.8 = 0.2 needed
  EXPECT_FALSE(run_counts(medium, PhraseType::pp, s, minimum, intensity));
  EXPECT_TRUE(run_counts(big, PhraseType::pp, s, minimum, intensity));
  // A still motion: adaptive never lowers the amplitude minimum (0.06).
  EXPECT_TRUE(run_counts({1, {0, 9}, 0.061}, PhraseType::pp, s, minimum, PerType{}));
  EXPECT_FALSE(run_counts({1, {0, 9}, 0.059}, PhraseType::pp, s, minimum, PerType{}));
  // Relations: as under amplitude, whatever the intensity.
  intensity[static_cast<int>(PhraseType::prpp)] = 5.0;
  EXPECT_TRUE(run_counts({1, {0, 9}, 0.03}, PhraseType::prpp, s, minimum, intensity));
  EXPECT_FALSE(run_counts({1, {0, 9}, 0.029}, PhraseType::prpp, s, minimum, intensity));
}

TEST(AmplitudeCriterion, RelationMargin) {
  CriterionSettings s{Criterion::sign, 5, {}};
  PerType minimum{};
  minimum[static_cast<int>(PhraseType::lop)] = 0.03;
  EXPECT_EQ(relation_margin(PhraseType::lop, s, minimum, 1e-4), 0.0);  // the classes
  s.criterion = Criterion::amplitude;
  EXPECT_EQ(relation_margin(PhraseType::lop, s, minimum, 1e-4), 0.03);
  EXPECT_EQ(relation_margin(PhraseType::prpp, s, minimum, 1e-4), 0.0);  // minimum 0: KP's runs
  EXPECT_EQ(relation_margin(PhraseType::lop, s, minimum, 0.05), 0.0);   // not above the threshold
}

TEST(StandingHeight, HandBuiltPose) {
  const double expected = 0.2 + 0.5 + std::sqrt(0.0125) + 0.45 + 0.4;  // standing_pose.h
  std::vector<float> joints = kpe_test::joints_of(std::vector<kpe_test::Pose>(40, kpe_test::standing_pose()));
  EXPECT_NEAR(standing_height(joints.data(), 40), expected, 1e-5);
  EXPECT_NEAR(standing_height(joints.data(), 1), expected, 1e-5);
  // Only the first kHeightFrames frames count: a head that rises after them
  // does not change the height, and a crouch in a minority of them is
  // outvoted by the median.
  constexpr int kHead = 10;
  for (int64_t f = kHeightFrames; f < 40; ++f) joints[(f * kNumJoints + kHead) * 3 + 2] += 1.0f;
  for (int64_t f = 0; f < 5; ++f) joints[(f * kNumJoints + kHead) * 3 + 2] -= 0.1f;
  EXPECT_NEAR(standing_height(joints.data(), 40), expected, 1e-5);
  // All frames crouched by 10 cm: the height follows.
  for (int64_t f = 0; f < 40; ++f) joints[(f * kNumJoints + kHead) * 3 + 2] -= f < 5 ? 0.0f : 0.1f;
  EXPECT_NEAR(standing_height(joints.data(), 40), expected - 0.1, 1e-5);
  EXPECT_EQ(standing_height(joints.data(), 0), 0.0);
}

TEST(CriterionOptions, CriterionIds) {
  for (Criterion c : {Criterion::sign, Criterion::amplitude, Criterion::adaptive})
    EXPECT_EQ(criterion_from_id(criterion_id(c)), c);
  try {
    criterion_from_id("size");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--criterion 'size': not a criterion (sign, amplitude or adaptive)");
  }
  EXPECT_THROW(criterion_from_id(""), InputError);
  EXPECT_THROW(criterion_from_id("Sign"), InputError);
}

TEST(CriterionOptions, MinAmplitude) {
  CriterionSettings s;
  parse_min_amplitude("lap=0.5", s);
  parse_min_amplitude("gvp=0", s);
  EXPECT_EQ(s.min_amplitude[static_cast<int>(PhraseType::lap)], 0.5);
  EXPECT_EQ(s.min_amplitude[static_cast<int>(PhraseType::gvp)], 0.0);
  EXPECT_FALSE(s.min_amplitude[static_cast<int>(PhraseType::pp)]);
  const auto message = [&](const char* text) {
    try {
      parse_min_amplitude(text, s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("pp"), "--min-amplitude 'pp': expected TYPE=VALUE (TYPE one of pp, pdp, prpp, lop, lap, gvp)");
  EXPECT_EQ(message("xx=1"),
            "--min-amplitude 'xx=1': 'xx' is not a phrase type (pp, pdp, prpp, lop, lap, gvp)");
  for (const char* bad : {"pp=", "pp=-0.1", "pp=abc", "pp=1x", "pp=inf", "pp=nan", "pp=1e999"})
    EXPECT_NE(message(bad).find("is not a finite number >= 0"), std::string::npos) << bad;
  EXPECT_EQ(s.min_amplitude[static_cast<int>(PhraseType::pp)], std::nullopt);  // nothing set by a refused one
}

}  // namespace
}  // namespace kpe
