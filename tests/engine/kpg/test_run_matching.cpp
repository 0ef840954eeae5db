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

// The frame-level scan: frame f counts for a clause when the clause's sign
// is there and the maximal run through f, found by walking out from f, is
// at least min_run long with a summed weight of at least `cut`.
struct Scan {
  const RandomKp& kp;
  int m;
  double cut;
  FrameRange run_at(int64_t f, int c) const {
    int64_t a = f, b = f;
    while (a > 0 && kp.at(a - 1, c) == kp.at(f, c)) --a;
    while (b + 1 < kp.frames && kp.at(b + 1, c) == kp.at(f, c)) ++b;
    return {a, b};
  }
  double amplitude_at(int64_t f, int c) const {
    const FrameRange r = run_at(f, c);
    double sum = 0;
    for (int64_t g = r.first; g <= r.last; ++g) sum += kp.weight[g * kNumPhrases + c];
    return sum;
  }
  bool counts(int64_t f, const Clause& k) const {
    if (f < 0 || f >= kp.frames || kp.at(f, k.column) != k.sign) return false;
    return run_at(f, k.column).length() >= m && amplitude_at(f, k.column) >= cut;
  }
  bool starts(int64_t f, const Clause& k) const { return counts(f, k) && !counts(f - 1, k); }
  int64_t end_of(int64_t f, const Clause& k) const {
    while (counts(f + 1, k)) ++f;
    return f;
  }

  std::vector<QueryMatch> matches(const PhraseQuery& q) const {
    std::vector<QueryMatch> out;
    const Clause& a = q.clauses[0];
    switch (q.category) {
      case PromptCategory::single:
      case PromptCategory::repeat: {
        std::vector<int64_t> starts_of_a;
        for (int64_t f = 0; f < kp.frames; ++f)
          if (starts(f, a)) starts_of_a.push_back(f);
        const size_t n = q.repetitions;
        for (size_t i = 0; i + n <= starts_of_a.size(); i += n) {
          double amp = 1e300;
          for (size_t k = i; k < i + n; ++k) amp = std::min(amp, amplitude_at(starts_of_a[k], a.column));
          out.push_back({{starts_of_a[i], end_of(starts_of_a[i + n - 1], a)}, amp});
        }
        return out;
      }
      case PromptCategory::flip: {
        const Clause back{a.column, -a.sign};
        for (int64_t i = 0; i + 2 * m <= kp.frames; ++i) {
          bool ok = true;
          for (int64_t f = i; f < i + m; ++f) ok = ok && counts(f, a) && counts(f + m, back);
          if (ok && !counts(i + m, a) && !counts(i + m - 1, back))
            out.push_back({{i, i + 2 * m - 1},
                           std::min(amplitude_at(i, a.column), amplitude_at(i + m, a.column))});
        }
        return out;
      }
      case PromptCategory::sequence: {
        const Clause& b = q.clauses[1];
        for (int64_t after = -1;;) {
          int64_t f = after + 1;
          while (f < kp.frames && !starts(f, a)) ++f;
          if (f >= kp.frames) return out;
          int64_t g = end_of(f, a) + 1;
          while (g < kp.frames && !starts(g, b)) ++g;
          if (g >= kp.frames) return out;
          out.push_back({{f, end_of(g, b)}, std::min(amplitude_at(f, a.column), amplitude_at(g, b.column))});
          after = end_of(g, b);
        }
      }
      case PromptCategory::simultaneous: {
        const auto all = [&](int64_t f) {
          return std::all_of(q.clauses.begin(), q.clauses.end(), [&](const Clause& k) { return counts(f, k); });
        };
        for (int64_t f = 0; f < kp.frames;) {
          if (!all(f)) {
            ++f;
            continue;
          }
          int64_t e = f;
          while (e + 1 < kp.frames && all(e + 1)) ++e;
          if (e - f + 1 >= m) {
            double amp = 1e300;
            for (const Clause& k : q.clauses) amp = std::min(amp, amplitude_at(f, k.column));
            out.push_back({{f, e}, amp});
          }
          f = e + 1;
        }
        return out;
      }
    }
    return out;
  }
};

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
      const std::vector<QueryMatch> expected = Scan{kp, m, cut}.matches(q);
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
