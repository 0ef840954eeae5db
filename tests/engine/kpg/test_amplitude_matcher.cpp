// AmplitudeMatcher on random KP, fed in random pieces: under the sign rule,
// and under the amplitude criterion with every minimum 0, its earliest
// match is evaluate_prompt's, for every prompt form; with minimums, a
// prompt whose runs are too small no longer holds.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "engine/kpg/amplitude_matcher.h"
#include "engine/kpg/prompt_eval.h"

namespace kpe {
namespace {

constexpr int m = 5;
constexpr int kPp = 2, kPdp = 60, kPrpp = 100;  // pp:left_wrist:ud, a pdp and a prpp column

struct RandomKp {
  int64_t frames;
  std::vector<int8_t> kp;
  std::vector<float> indicators;
};

// Runs of a few to a dozen frames of random classes in three columns, each
// frame's indicator of its class's sign and a random size.
RandomKp random_kp(int64_t frames, std::mt19937_64& rng) {
  RandomKp r{frames, std::vector<int8_t>(frames * kNumPhrases, 0), std::vector<float>(frames * kNumPhrases, 0)};
  std::uniform_int_distribution<int> cls(-1, 1), change(0, 4);
  std::uniform_real_distribution<float> size(2e-4f, 0.05f);
  for (int column : {kPp, kPdp, kPrpp}) {
    int8_t c = 0;
    for (int64_t f = 0; f < frames; ++f) {
      if (change(rng) == 0) c = static_cast<int8_t>(cls(rng));
      r.kp[f * kNumPhrases + column] = c;
      r.indicators[f * kNumPhrases + column] = c * size(rng);
    }
  }
  return r;
}

std::vector<Prompt> prompts() {
  std::vector<Prompt> out;
  for (int a : {kPp, kPdp, kPrpp})
    for (int sa : {1, -1}) {
      out.push_back({PromptCategory::single, {a, sa}, {}, 1});
      out.push_back({PromptCategory::repeat, {a, sa}, {}, 2});
      out.push_back({PromptCategory::repeat, {a, sa}, {}, 3});
      out.push_back({PromptCategory::flip, {a, sa}, {}, 1});
      for (int b : {kPp, kPdp, kPrpp})
        for (int sb : {1, -1}) {
          if (a == b) continue;
          out.push_back({PromptCategory::sequence, {a, sa}, {b, sb}, 1});
          out.push_back({PromptCategory::simultaneous, {a, sa}, {b, sb}, 1});
        }
    }
  return out;
}

// The matcher fed `seq` in pieces cut at random frames.
AmplitudeMatches match_in_pieces(const Prompt& p, const RandomKp& r, const CriterionSettings& settings,
                                 std::mt19937_64& rng) {
  AmplitudeMatcher matcher(p, Catalog::get(Profile::paper), {}, settings, 1e-4, 1.6);
  std::uniform_int_distribution<int64_t> piece(1, 40);
  for (int64_t f = 0; f < r.frames;) {
    const int64_t n = std::min(piece(rng), r.frames - f);
    matcher.add({r.kp.data() + f * kNumPhrases, n}, r.indicators.data() + f * kNumPhrases, f);
    f += n;
  }
  return matcher.finish(r.frames);
}

TEST(AmplitudeMatcher, MinimumsZeroAndTheSignRuleAreEvaluatePrompt) {
  std::mt19937_64 rng(5);
  CriterionSettings zero{Criterion::amplitude, m, {}};
  for (auto& v : zero.min_amplitude) v = 0.0;
  int held = 0, total = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const RandomKp r = random_kp(20 + trial * 13, rng);
    for (const Prompt& p : prompts()) {
      const std::optional<FrameRange> expected = evaluate_prompt(p, {r.kp.data(), r.frames}, m);
      const AmplitudeMatches got = match_in_pieces(p, r, zero, rng);
      SCOPED_TRACE(std::string(category_id(p.category)) + " trial " + std::to_string(trial));
      ASSERT_EQ(got.sign.has_value(), expected.has_value());
      ASSERT_EQ(got.amplitude.has_value(), expected.has_value());
      if (expected) {
        EXPECT_EQ(got.sign->frames, *expected);
        EXPECT_EQ(got.amplitude->frames, *expected);
        EXPECT_EQ(got.amplitude->amplitude, got.sign->amplitude);
      }
      held += expected.has_value();
      ++total;
    }
  }
  EXPECT_GT(held, total / 10);  // the random KP gives both outcomes
  EXPECT_LT(held, total * 9 / 10);
}

TEST(AmplitudeMatcher, RunsBelowTheMinimumDoNotCount) {
  // pp:left_wrist:ud rises 2 cm a frame for 10 frames (20 cm), then 1 cm a
  // frame for 10 (10 cm); the default minimum, 0.08 x 1.6 m = 12.8 cm
  // (amplitude_defaults.cpp), keeps the first run only.
  RandomKp r{30, std::vector<int8_t>(30 * kNumPhrases, 0), std::vector<float>(30 * kNumPhrases, 0)};
  for (int64_t f = 0; f < 21; ++f) {
    if (f == 10) continue;  // a still frame between the runs
    r.kp[f * kNumPhrases + kPp] = 1;
    r.indicators[f * kNumPhrases + kPp] = f < 10 ? 0.02f : 0.01f;
  }
  std::mt19937_64 rng(1);
  const CriterionSettings amplitude{Criterion::amplitude, m, {}};
  const Prompt twice{PromptCategory::repeat, {kPp, 1}, {}, 2}, once{PromptCategory::single, {kPp, 1}, {}, 1};
  const AmplitudeMatches t = match_in_pieces(twice, r, amplitude, rng);
  ASSERT_TRUE(t.sign);
  EXPECT_EQ(t.sign->frames, (FrameRange{0, 20}));
  EXPECT_NEAR(t.sign->amplitude, 0.1, 1e-6);  // the smaller of 0.2 and 0.1
  EXPECT_FALSE(t.amplitude);
  const AmplitudeMatches o = match_in_pieces(once, r, amplitude, rng);
  ASSERT_TRUE(o.amplitude);
  EXPECT_EQ(o.amplitude->frames, (FrameRange{0, 9}));
  EXPECT_NEAR(o.amplitude->amplitude, 0.2, 1e-6);
  // Adaptive: the intensity is 0.2, a quarter of it 0.05, below the
  // minimum, which adaptive never lowers: as under amplitude.
  EXPECT_FALSE(match_in_pieces(twice, r, {Criterion::adaptive, m, {}}, rng).amplitude);
  const AmplitudeMatches a = match_in_pieces(once, r, {Criterion::adaptive, m, {}}, rng);
  ASSERT_TRUE(a.amplitude);
  EXPECT_EQ(a.amplitude->frames, (FrameRange{0, 9}));
}

}  // namespace
}  // namespace kpe
