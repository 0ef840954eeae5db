// The KPG evaluation rules on hand-built KP sequences: hits, near misses
// (runs of m-1 frames, a gap between signs), overlapping and reversed orders,
// runs at the ends of a motion; the activity measure and the score.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "engine/kpg/activity.h"
#include "engine/kpg/kpg_score.h"
#include "engine/kpg/prompt_eval.h"

namespace kpe {
namespace {

constexpr int kA = 2, kB = 390;  // pp left wrist ud, gvp fb
constexpr int m = 5;

// KP rows where column kA follows pattern `a` and kB follows `b`
// ('+' = 1, '-' = -1, '0' = 0); other columns are 0.
struct Kp {
  std::vector<int8_t> cells;
  int64_t frames;
  Kp(const std::string& a, const std::string& b = "") : frames(static_cast<int64_t>(std::max(a.size(), b.size()))) {
    cells.assign(frames * kNumPhrases, 0);
    set(kA, a);
    set(kB, b);
  }
  void set(int column, const std::string& pattern) {
    for (size_t f = 0; f < pattern.size(); ++f)
      cells[f * kNumPhrases + column] = pattern[f] == '+' ? 1 : pattern[f] == '-' ? -1 : 0;
  }
  KpSequence seq() const { return {cells.data(), frames}; }
};

std::optional<FrameRange> eval(PromptCategory c, int sign, const Kp& kp, int reps = 1, int sign_b = 1) {
  return evaluate_prompt({c, {kA, sign}, {kB, sign_b}, reps}, kp.seq(), m);
}

TEST(KpgEval, Runs) {
  const Kp kp("+++++0++++-----+++++++");
  EXPECT_EQ(phrase_runs(kp.seq(), kA, 1, m), (std::vector<FrameRange>{{0, 4}, {15, 21}}));
  EXPECT_EQ(phrase_runs(kp.seq(), kA, -1, m), (std::vector<FrameRange>{{10, 14}}));
  EXPECT_EQ(phrase_runs(kp.seq(), kA, 1, 4).size(), 3u);
  EXPECT_TRUE(phrase_runs(kp.seq(), kB, 1, 1).empty());
}

TEST(KpgEval, Single) {
  EXPECT_EQ(eval(PromptCategory::single, 1, Kp("00+++++00")), (FrameRange{2, 6}));
  EXPECT_FALSE(eval(PromptCategory::single, 1, Kp("00++++000")));  // m-1 frames
  EXPECT_FALSE(eval(PromptCategory::single, -1, Kp("00+++++00")));  // the other sign
  EXPECT_EQ(eval(PromptCategory::single, 1, Kp("+++++")), (FrameRange{0, 4}));  // the whole motion
  EXPECT_EQ(eval(PromptCategory::single, -1, Kp("0000+++-----")), (FrameRange{7, 11}));  // at the end
  EXPECT_FALSE(eval(PromptCategory::single, 1, Kp("++++0++++0++++")));  // broken runs
}

TEST(KpgEval, Repeat) {
  EXPECT_EQ(eval(PromptCategory::repeat, 1, Kp("+++++0+++++"), 2), (FrameRange{0, 10}));
  EXPECT_FALSE(eval(PromptCategory::repeat, 1, Kp("+++++0+++++"), 3));
  EXPECT_EQ(eval(PromptCategory::repeat, 1, Kp("+++++-----+++++0000+++++"), 3), (FrameRange{0, 23}));
  EXPECT_FALSE(eval(PromptCategory::repeat, 1, Kp("+++++0++++0+++++"), 3));  // middle run m-1
  EXPECT_FALSE(eval(PromptCategory::repeat, 1, Kp("++++++++++"), 2));  // one long run is one run
}

TEST(KpgEval, Flip) {
  EXPECT_EQ(eval(PromptCategory::flip, 1, Kp("+++++-----")), (FrameRange{0, 9}));
  EXPECT_EQ(eval(PromptCategory::flip, 1, Kp("0+++++++-------0")), (FrameRange{3, 12}));
  EXPECT_FALSE(eval(PromptCategory::flip, 1, Kp("++++-----")));   // first part m-1
  EXPECT_FALSE(eval(PromptCategory::flip, 1, Kp("+++++----")));   // second part m-1
  EXPECT_FALSE(eval(PromptCategory::flip, 1, Kp("+++++0-----")));  // a gap between the signs
  EXPECT_FALSE(eval(PromptCategory::flip, 1, Kp("-----+++++")));  // reversed
  EXPECT_EQ(eval(PromptCategory::flip, -1, Kp("-----+++++")), (FrameRange{0, 9}));
  // The first transition fails (m-1 after it), a later one holds.
  EXPECT_EQ(eval(PromptCategory::flip, 1, Kp("+++++----0+++++-----")), (FrameRange{10, 19}));
}

TEST(KpgEval, Sequence) {
  EXPECT_EQ(eval(PromptCategory::sequence, 1, Kp("+++++00000", "00000+++++")), (FrameRange{0, 9}));
  EXPECT_EQ(eval(PromptCategory::sequence, 1, Kp("+++++00000000", "00000000+++++")), (FrameRange{0, 12}));
  EXPECT_FALSE(eval(PromptCategory::sequence, 1, Kp("00000+++++", "+++++00000")));  // reversed
  EXPECT_FALSE(eval(PromptCategory::sequence, 1, Kp("+++++00000", "0000+++++0")));  // starts on A's last frame
  EXPECT_FALSE(eval(PromptCategory::sequence, 1, Kp("++++++++++", "+++++++++++++++")));  // overlapping
  EXPECT_FALSE(eval(PromptCategory::sequence, 1, Kp("+++++00000", "00000++++0")));  // B m-1
  // B before and after A: the later run counts.
  EXPECT_EQ(eval(PromptCategory::sequence, 1, Kp("00000+++++00000", "+++++00000+++++")), (FrameRange{5, 14}));
  EXPECT_FALSE(eval(PromptCategory::sequence, 1, Kp("+++++00000", "00000-----")));  // B's other sign
  EXPECT_EQ(eval(PromptCategory::sequence, 1, Kp("+++++00000", "00000-----"), 1, -1), (FrameRange{0, 9}));
}

TEST(KpgEval, Simultaneous) {
  EXPECT_EQ(eval(PromptCategory::simultaneous, 1, Kp("00++++++++", "++++++++00")), (FrameRange{2, 7}));
  EXPECT_FALSE(eval(PromptCategory::simultaneous, 1, Kp("00000+++++", "+++++++++0")));  // m-1 together
  EXPECT_FALSE(eval(PromptCategory::simultaneous, 1, Kp("+++++00000", "00000+++++")));  // one after the other
  EXPECT_EQ(eval(PromptCategory::simultaneous, -1, Kp("0000000-----", "++++++++++++")), (FrameRange{7, 11}));
}

TEST(KpgEval, Activity) {
  const Catalog& c = Catalog::get(Profile::paper);
  Kp kp("+++++00000", "0----00000");
  kp.set(34, "0000000000");
  kp.set(115, "++++++++++");  // prpp: not dynamic, never counted
  kp.set(381, "++++0-----");  // lap: the -1 run counts
  kp.set(0, "++++0++++0");    // only m-1 runs
  // 126 dynamic columns (34 pp, 81 pdp, 8 lap, 3 gvp); kA and 381 are active.
  EXPECT_DOUBLE_EQ(motion_activity(kp.seq(), c, {}, m), 2.0 / 126.0);
  std::vector<uint8_t> available(kNumPhrases, 1);
  available[381] = 0;
  available[0] = 0;
  EXPECT_DOUBLE_EQ(motion_activity(kp.seq(), c, available, m), 1.0 / 124.0);
  EXPECT_DOUBLE_EQ(motion_activity(kp.seq(), c, {}, 4), 4.0 / 126.0);
}

// A pattern of random runs of +, - and 0, 1 to 12 frames each.
std::string random_pattern(std::mt19937& rng, size_t frames) {
  std::string out;
  while (out.size() < frames) out += std::string(1 + rng() % 12, "+-0"[rng() % 3]);
  out.resize(frames);
  return out;
}

// The rules of prompt_eval.h read off the patterns frame by frame.
std::vector<FrameRange> runs_in(const std::string& p, char c) {
  std::vector<FrameRange> out;
  for (size_t f = 0; f < p.size();) {
    size_t e = f;
    while (e < p.size() && p[e] == p[f]) ++e;
    if (p[f] == c && e - f >= static_cast<size_t>(m)) out.push_back({int64_t(f), int64_t(e) - 1});
    f = e;
  }
  return out;
}

std::optional<FrameRange> by_definition(const Prompt& pr, const std::string& a, const std::string& b) {
  const char sa = pr.first.sign > 0 ? '+' : '-', sb = pr.second.sign > 0 ? '+' : '-';
  const std::string& pb = pr.second.column == kA ? a : b;
  switch (pr.category) {
    case PromptCategory::single:
    case PromptCategory::repeat: {
      const auto runs = runs_in(a, sa);
      if (static_cast<int>(runs.size()) < pr.repetitions) return std::nullopt;
      return FrameRange{runs[0].first, runs[pr.repetitions - 1].last};
    }
    case PromptCategory::flip:
      for (size_t i = 0; i + 2 * m <= a.size(); ++i)
        if (a.substr(i, m) == std::string(m, sa) && a.substr(i + m, m) == std::string(m, sa == '+' ? '-' : '+'))
          return FrameRange{int64_t(i), int64_t(i) + 2 * m - 1};
      return std::nullopt;
    case PromptCategory::sequence: {
      const auto runs_a = runs_in(a, sa);
      if (runs_a.empty()) return std::nullopt;
      for (const FrameRange& r : runs_in(pb, sb))
        if (r.first > runs_a[0].last) return FrameRange{runs_a[0].first, r.last};
      return std::nullopt;
    }
    case PromptCategory::simultaneous: {
      std::string both(a.size(), '0');
      for (size_t f = 0; f < a.size(); ++f)
        if (a[f] == sa && pb[f] == sb) both[f] = '+';
      const auto runs = runs_in(both, '+');
      if (runs.empty()) return std::nullopt;
      return runs[0];
    }
  }
  return std::nullopt;
}

// Fed in random pieces, the matcher and the activity give the answers of
// the whole sequence, and the matcher those of the rules.
TEST(KpgEval, PiecesGiveTheAnswersOfTheWholeAndOfTheRules) {
  std::mt19937 rng(7);
  const Catalog& c = Catalog::get(Profile::paper);
  int held = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::string a = random_pattern(rng, 80), b = random_pattern(rng, 80);
    const Kp kp(a, b);
    std::vector<int64_t> cuts{0};  // piece boundaries
    while (cuts.back() < kp.frames) cuts.push_back(std::min<int64_t>(kp.frames, cuts.back() + 1 + rng() % 9));
    const int sign = trial % 2 ? 1 : -1;
    const std::vector<Prompt> prompts = {
        {PromptCategory::single, {kA, sign}, {}, 1},          {PromptCategory::repeat, {kA, sign}, {}, 2},
        {PromptCategory::repeat, {kA, sign}, {}, 3},          {PromptCategory::flip, {kA, sign}, {}, 1},
        {PromptCategory::sequence, {kA, sign}, {kB, 1}, 1},   {PromptCategory::sequence, {kA, sign}, {kA, sign}, 1},
        {PromptCategory::sequence, {kA, sign}, {kA, -sign}, 1}, {PromptCategory::simultaneous, {kA, sign}, {kB, -1}, 1},
    };
    for (const Prompt& p : prompts) {
      SCOPED_TRACE(a + " / " + b + ": " + std::string(category_id(p.category)));
      PromptMatcher matcher(p, m);
      for (size_t i = 0; i + 1 < cuts.size(); ++i)
        matcher.add({kp.cells.data() + cuts[i] * kNumPhrases, cuts[i + 1] - cuts[i]}, cuts[i]);
      const std::optional<FrameRange> expected = by_definition(p, a, b);
      EXPECT_EQ(matcher.finish(kp.frames), expected);
      EXPECT_EQ(evaluate_prompt(p, kp.seq(), m), expected);
      held += expected.has_value();
    }
    ActivityTracker activity(c, {}, m);
    for (size_t i = 0; i + 1 < cuts.size(); ++i)
      activity.add({kp.cells.data() + cuts[i] * kNumPhrases, cuts[i + 1] - cuts[i]}, cuts[i]);
    EXPECT_EQ(activity.finish(kp.frames), motion_activity(kp.seq(), c, {}, m));
    EXPECT_EQ(motion_activity(kp.seq(), c, {}, m),
              ((runs_in(a, '+').empty() && runs_in(a, '-').empty() ? 0 : 1) +
               (runs_in(b, '+').empty() && runs_in(b, '-').empty() ? 0 : 1)) / 126.0);
  }
  EXPECT_GT(held, 300);  // the prompts hold often enough to test where
}

TEST(KpgEval, Score) {
  const Catalog& c = Catalog::get(Profile::paper);
  auto sample = [](const std::string& name, Prompt p, std::optional<bool> hit, double activity) {
    return KpgSample{name, "", p, hit, std::nullopt, replication_of(name), activity, {}, {}, {}};
  };
  const Prompt single_pp{PromptCategory::single, {kA, 1}, {}, 1};
  const Prompt seq_pp_gvp{PromptCategory::sequence, {kA, 1}, {kB, 1}, 1};
  const std::vector<KpgSample> samples = {
      sample("rep0/a", single_pp, true, 0.5), sample("rep0/b", seq_pp_gvp, false, 0.1),
      sample("rep1/a", single_pp, true, 0.3), sample("rep1/b", seq_pp_gvp, true, 0.1),
      sample("rep1/c", single_pp, std::nullopt, 0.0)};
  const KpgScore s = score_samples(samples, c);
  EXPECT_EQ(s.evaluated, 4);
  EXPECT_EQ(s.not_evaluated, 1);
  EXPECT_DOUBLE_EQ(s.accuracy, 0.75);
  EXPECT_DOUBLE_EQ(s.activity, 1.0 / 5.0);
  EXPECT_EQ(s.per_category.at("single").count, 2);
  EXPECT_DOUBLE_EQ(s.per_category.at("single").accuracy, 1.0);
  EXPECT_DOUBLE_EQ(s.per_category.at("sequence").accuracy, 0.5);
  EXPECT_EQ(s.per_type.at("pp").count, 4);
  EXPECT_EQ(s.per_type.at("gvp").count, 2);
  EXPECT_DOUBLE_EQ(s.per_type.at("gvp").accuracy, 0.5);
  ASSERT_TRUE(s.replications);
  EXPECT_EQ(s.replications->count, 2);
  // Replication accuracies 0.5 and 1.0: mean 0.75, sigma 0.25.
  EXPECT_DOUBLE_EQ(s.replications->mean, 0.75);
  EXPECT_NEAR(s.replications->conf_interval, 1.96 * 0.25 / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(replication_of("rep12/x"), 12);
  EXPECT_EQ(replication_of("rep/x"), -1);
  EXPECT_EQ(replication_of("repx/1"), -1);
  EXPECT_EQ(replication_of("sample_3"), -1);
}

}  // namespace
}  // namespace kpe
