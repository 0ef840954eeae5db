// Query matching over counting runs (run_matching.h) against an independent
// frame-level scan of the same query, on random KP with random run
// amplitudes and a random amplitude cut (so counting runs are a subset of
// the runs, as under the amplitude criteria); and, under the sign
// criterion, the first match against evaluate_prompt for every prompt form,
// the released kpg.txt's prompts included when ../shared is there.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "engine/kpg/prompt_eval.h"
#include "engine/kpg/prompt_parser.h"
#include "engine/kpg/run_matching.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/query_scan.h"

namespace kpe {
namespace {

const Catalog& paper() { return Catalog::get(Profile::paper); }

// Random KP over every column: each column keeps its class from frame to
// frame but with probability `change` draws a new one, so runs of every
// length around min_run occur. `weight`: a random amount per cell, a run's
// amplitude is the sum of its cells' (as a differenced type's).
struct RandomKp {
  int64_t frames;
  std::vector<int8_t> kp;
  std::vector<float> weight;
  RandomKp(int64_t n, double change, std::mt19937& rng) : frames(n), kp(n * kNumPhrases), weight(n * kNumPhrases) {
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<int> v(-1, 1);
    for (int c = 0; c < kNumPhrases; ++c)
      for (int64_t f = 0; f < n; ++f) {
        kp[f * kNumPhrases + c] = (f == 0 || u(rng) < change) ? v(rng) : kp[(f - 1) * kNumPhrases + c];
        weight[f * kNumPhrases + c] = static_cast<float>(u(rng));
      }
  }
  int8_t at(int64_t f, int c) const { return kp[f * kNumPhrases + c]; }
  KpSequence seq() const { return {kp.data(), frames}; }
};

// The counting runs of a column: maximal runs of a nonzero class with at
// least min_run frames and an amplitude of at least `cut`.
std::vector<AmplitudeRun> counting_runs(const RandomKp& kp, int column, int min_run, double cut) {
  std::vector<AmplitudeRun> out;
  for (int64_t f = 0; f < kp.frames;) {
    int64_t e = f;
    double sum = 0;
    while (e < kp.frames && kp.at(e, column) == kp.at(f, column)) sum += kp.weight[e++ * kNumPhrases + column];
    if (kp.at(f, column) != 0 && e - f >= min_run && sum >= cut)
      out.push_back({kp.at(f, column), {f, e - 1}, sum});
    f = e;
  }
  return out;
}

// The frame-level oracle: the maximal run through f, found by walking out
// from f, counts when it has the clause's sign, at least min_run frames and
// a summed weight of at least `cut`.
kpe_test::QueryScan frame_scan(const RandomKp& kp, int m, double cut) {
  return kpe_test::QueryScan(kp.frames, m, [&kp, m, cut](int64_t f, const Clause& k) -> std::optional<kpe_test::CountingRun> {
    const int c = k.column;
    if (kp.at(f, c) != k.sign) return std::nullopt;
    int64_t a = f, b = f;
    while (a > 0 && kp.at(a - 1, c) == kp.at(f, c)) --a;
    while (b + 1 < kp.frames && kp.at(b + 1, c) == kp.at(f, c)) ++b;
    double sum = 0;
    for (int64_t g = a; g <= b; ++g) sum += kp.weight[g * kNumPhrases + c];
    if (b - a + 1 < m || sum < cut) return std::nullopt;
    return kpe_test::CountingRun{{a, b}, sum};
  });
}

std::vector<QueryMatch> matched(const PhraseQuery& q, const RandomKp& kp, int m, double cut, int64_t limit = INT64_MAX) {
  std::vector<std::vector<AmplitudeRun>> runs;
  for (const Clause& k : q.clauses) runs.push_back(counting_runs(kp, k.column, m, cut));
  return query_matches(q, runs, m, limit);
}

// Random queries of every form over a few columns (some shared, so that a
// clause's column may be another's, with either sign).
PhraseQuery random_query(std::mt19937& rng) {
  std::uniform_int_distribution<int> column(0, 3), sign(0, 1), form(0, 5);
  const auto clause = [&] { return Clause{column(rng) * 97, sign(rng) ? 1 : -1}; };
  PhraseQuery q;
  switch (form(rng)) {
    case 0: q = {PromptCategory::single, {clause()}, 1}; break;
    case 1: q = {PromptCategory::repeat, {clause()}, 2 + sign(rng)}; break;
    case 2: q = {PromptCategory::flip, {clause()}, 1}; break;
    case 3: q = {PromptCategory::sequence, {clause(), clause()}, 1}; break;
    case 4: q = {PromptCategory::simultaneous, {clause(), clause()}, 1}; break;
    default: q = {PromptCategory::simultaneous, {clause(), clause(), clause()}, 1}; break;
  }
  return q;
}

TEST(RunMatching, AgainstAFrameScan) {
  std::mt19937 rng(21);
  std::map<PromptCategory, int> with_matches;
  for (int trial = 0; trial < 400; ++trial) {
    const int m = 1 + trial % 6;
    const RandomKp kp(60 + trial % 90, 0.08 + 0.3 * (trial % 4) / 4.0, rng);
    const double cut = trial % 3 == 0 ? 0.0 : 0.4 * m;  // none, or about a run of m's
    for (int k = 0; k < 6; ++k) {
      const PhraseQuery q = random_query(rng);
      const std::vector<QueryMatch> expected = frame_scan(kp, m, cut).matches(q);
      ASSERT_EQ(matched(q, kp, m, cut), expected) << "trial " << trial << " category " << category_id(q.category);
      if (!expected.empty()) ++with_matches[q.category];
      const int64_t limit = 1 + trial % 3;
      const std::vector<QueryMatch> first(expected.begin(), expected.begin() + std::min<int64_t>(limit, expected.size()));
      ASSERT_EQ(matched(q, kp, m, cut, limit), first);
    }
  }
  // Every form was tried where it holds, not only where it fails.
  for (int c = 0; c < kNumPromptCategories; ++c) EXPECT_GT(with_matches[PromptCategory(c)], 20) << c;
}

TEST(RunMatching, HandBuilt) {
  // Column 0: "++++0+++++----" with m = 3, every run counting.
  std::vector<AmplitudeRun> runs{{1, {0, 3}, 0.5}, {1, {5, 9}, 0.2}, {-1, {10, 13}, 0.7}};
  const auto q = [](PromptCategory c, int sign, int reps = 1) { return PhraseQuery{c, {{0, sign}}, reps}; };
  const std::vector<std::vector<AmplitudeRun>> one{runs};
  EXPECT_EQ(query_matches(q(PromptCategory::single, 1), one, 3),
            (std::vector<QueryMatch>{{{0, 3}, 0.5}, {{5, 9}, 0.2}}));
  EXPECT_EQ(query_matches(q(PromptCategory::repeat, 1, 2), one, 3), (std::vector<QueryMatch>{{{0, 9}, 0.2}}));
  EXPECT_EQ(query_matches(q(PromptCategory::flip, 1), one, 3), (std::vector<QueryMatch>{{{7, 12}, 0.2}}));
  EXPECT_TRUE(query_matches(q(PromptCategory::flip, -1), one, 3).empty());
  // A then B on columns 0 (+) and 1 (+ at 2..6 and 11..15): A's first run
  // ends at 3, B's first run starts before that, its second after.
  const std::vector<std::vector<AmplitudeRun>> two{runs, {{1, {2, 6}, 0.9}, {1, {11, 15}, 0.3}}};
  EXPECT_EQ(query_matches({PromptCategory::sequence, {{0, 1}, {1, 1}}, 1}, two, 3),
            (std::vector<QueryMatch>{{{0, 15}, 0.3}}));
  // Both at once on 2..3 and 5..6: two frames each, under m = 3.
  EXPECT_TRUE(query_matches({PromptCategory::simultaneous, {{0, 1}, {1, 1}}, 1}, two, 3).empty());
  EXPECT_EQ(query_matches({PromptCategory::simultaneous, {{0, 1}, {1, 1}}, 1}, two, 2),
            (std::vector<QueryMatch>{{{2, 3}, 0.5}, {{5, 6}, 0.2}}));
}

// The sign criterion's counting runs: every run of a nonzero class with at
// least min_run frames (amplitudes play no part).
std::optional<FrameRange> first_match(const Prompt& p, const RandomKp& kp, int m) {
  const std::vector<QueryMatch> found = matched(query_of(p), kp, m, 0.0, 1);
  if (found.empty()) return std::nullopt;
  return found[0].frames;
}

TEST(RunMatching, FirstMatchIsEvaluatePrompts) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> column(0, kNumPhrases - 1), sign(0, 1);
  int held = 0, tried = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 2 + trial % 5;
    const RandomKp kp(50 + trial % 70, 0.1 + 0.25 * (trial % 3) / 3.0, rng);
    for (int c = 0; c < kNumPromptCategories; ++c) {
      const Clause a{column(rng), sign(rng) ? 1 : -1};
      const Clause b{trial % 7 == 0 ? a.column : column(rng), sign(rng) ? 1 : -1};
      const Prompt p{PromptCategory(c), a, b, c == 1 ? 2 + trial % 2 : 1};
      const auto expected = evaluate_prompt(p, kp.seq(), m);
      ASSERT_EQ(first_match(p, kp, m), expected) << "trial " << trial << " " << category_id(p.category);
      held += expected.has_value();
      ++tried;
    }
  }
  EXPECT_GT(held, tried / 4);
  EXPECT_LT(held, tried);
}

TEST(RunMatching, FirstMatchIsEvaluatePromptsOnTheReleasedPrompts) {
  const auto path = kpe_test::reference_dir() / "kpg.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no kpg.txt";
  const std::vector<Prompt> prompts = read_prompt_file(path.string(), PromptParser(paper()));
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    const int m = 5;
    const RandomKp kp(120, 0.06 + 0.05 * trial, rng);
    for (size_t i = 0; i < prompts.size(); ++i)
      ASSERT_EQ(first_match(prompts[i], kp, m), evaluate_prompt(prompts[i], kp.seq(), m)) << "line " << i + 1;
  }
}

}  // namespace
}  // namespace kpe
