// The KPG evaluation rules on hand-built KP sequences: hits, near misses
// (runs of m-1 frames, a gap between signs), overlapping and reversed orders,
// runs at the ends of a motion; the activity measure and the score.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(KpgEval, Score) {
  const Catalog& c = Catalog::get(Profile::paper);
  auto sample = [](const std::string& name, Prompt p, std::optional<bool> hit, double activity) {
    return KpgSample{name, "", p, hit, std::nullopt, replication_of(name), activity};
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
