// The joint-space commands' steps on closed-form cases: rows between frame
// rates, known frames between rates, gap filling and seams, the random mask,
// KP edits (engine/joint/frame_times.h, gaps.h, frame_mask.h, kp_edit.h,
// masked_kp.h).
#include <gtest/gtest.h>

#include <vector>

#include "engine/base/error.h"
#include "engine/joint/frame_mask.h"
#include "engine/joint/frame_times.h"
#include "engine/joint/gaps.h"
#include "engine/joint/joint_space_model.h"
#include "engine/joint/kp_edit.h"
#include "engine/joint/masked_kp.h"

namespace kpe::joint {
namespace {

TEST(FrameTimes, FifteenToThirtyInterpolatesOddFramesAndHoldsTheEnd) {
  const std::vector<float> rows = {0, 10, 2, 20, 4, 40};  // 3 frames at 15 fps, width 2
  const std::vector<float> out = rows_at_rate(rows, 3, 15.0, 2, 6, 30.0);
  const std::vector<float> expected = {0, 10, 1, 15, 2, 20, 3, 30, 4, 40, 4, 40};
  EXPECT_EQ(out, expected);
}

TEST(FrameTimes, ToAnotherRateIsLinearInTime) {
  const std::vector<float> rows = {0, 3, 6, 9};  // value 3 i at 15 fps: 45 units / s
  const std::vector<float> out = rows_at_rate(rows, 4, 15.0, 1, 5, 20.0);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(out[i], std::min(45.0 * i / 20.0, 9.0), 1e-6) << i;
}

TEST(FrameTimes, AFrameIsKnownWhenTheFramesAroundItAre) {
  const std::vector<uint8_t> known = {1, 1, 0, 1, 1};  // at 60 fps
  // 30 fps frames 0, 1, 2 sit on 60 fps frames 0, 2, 4.
  EXPECT_EQ(known_at_rate(known, 60.0, 3, 30.0), (std::vector<uint8_t>{1, 0, 1}));
  // At 40 fps frame 1 is at 60 fps position 1.5 (frames 1 and 2, one unknown),
  // frame 2 on frame 3, frame 3 past the end (held: frame 4).
  EXPECT_EQ(known_at_rate(known, 60.0, 4, 40.0), (std::vector<uint8_t>{1, 0, 1, 1}));
}

TEST(Gaps, FillIsLinearBetweenKnownRowsAndHeldAtTheEnds) {
  std::vector<float> rows = {9, 0, 9, 9, 6, 9};
  const std::vector<uint8_t> known = {0, 1, 0, 0, 1, 0};
  fill_gaps(rows, known, 1);
  EXPECT_EQ(rows, (std::vector<float>{0, 0, 2, 4, 6, 6}));
}

TEST(Gaps, SeamsKeepKnownRowsAndBlendTheResiduals) {
  std::vector<float> decoded = {1, 1, 1, 1, 1, 1};
  const std::vector<float> given = {5, 3, 7, 7, 9, 7};
  const std::vector<uint8_t> known = {0, 1, 0, 0, 1, 0};
  join_seams(decoded, given, known, 1);
  // residuals at the known frames: 2 (frame 1) and 8 (frame 4); frames 2, 3
  // get 1 + 4 and 1 + 6; the ends the one residual beside them.
  EXPECT_EQ(decoded, (std::vector<float>{3, 3, 5, 7, 9, 9}));
}

TEST(FrameMask, MasksTheShareOfEverySequenceAndRepeatsWithTheSeed) {
  const std::vector<int64_t> offsets = {0, 10, 11, 31};
  const std::vector<uint8_t> a = random_frame_mask(offsets, 0.5, 7);
  EXPECT_EQ(a, random_frame_mask(offsets, 0.5, 7));
  EXPECT_NE(a, random_frame_mask(offsets, 0.5, 8));
  auto masked = [&](int64_t b, int64_t e) {
    int n = 0;
    for (int64_t i = b; i < e; ++i) n += a[i];
    return n;
  };
  EXPECT_EQ(masked(0, 10), 5);
  EXPECT_EQ(masked(10, 11), 0);  // one frame stays known
  EXPECT_EQ(masked(11, 31), 10);
  EXPECT_THROW(random_frame_mask(offsets, 1.0, 0), Error);
  EXPECT_THROW(random_frame_mask(offsets, -0.1, 0), Error);
}

TEST(KpEdit, ByIdentifierAndByEitherText) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  const KpEdit byId = parse_kp_edit("walk_001 pp:left_wrist:ud +1 10 40", catalog);
  EXPECT_EQ(byId.sequence, "walk_001");
  EXPECT_EQ(catalog[byId.column].id(), "pp:left_wrist:ud");
  EXPECT_EQ(byId.value, 1);
  EXPECT_EQ(byId.first, 10);
  EXPECT_EQ(byId.last, 40);
  const std::string up = catalog[byId.column].text(1), down = catalog[byId.column].text(-1);
  EXPECT_EQ(parse_kp_edit("a " + up + " -1 0 3", catalog).value, -1);
  const KpEdit negative = parse_kp_edit("a " + down + " +1 0 3", catalog);
  EXPECT_EQ(negative.column, byId.column);
  EXPECT_EQ(negative.value, -1);
  EXPECT_EQ(parse_kp_edit("a pp:left_wrist:ud 0 2 2", catalog).value, 0);
}

TEST(KpEdit, RefusesWhatIsWrongByName) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  auto message = [&](const std::string& text) {
    try {
      parse_kp_edit(text, catalog);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("a pp:left_wrist:sideways +1 1 2").find("unknown phrase"), std::string::npos);
  EXPECT_NE(message("a pp:left_wrist:ud +2 1 2").find("sign"), std::string::npos);
  EXPECT_NE(message("a pp:left_wrist:ud +1 x 2").find("FIRST"), std::string::npos);
  EXPECT_NE(message("a pp:left_wrist:ud +1 5 2").find("after LAST"), std::string::npos);
  EXPECT_NE(message("a +1 1 2").find("SEQUENCE PHRASE SIGN FIRST LAST"), std::string::npos);
}

TEST(MaskedKp, UnknownFramesAreZeroAndEditsAreKept) {
  std::vector<float> kp(3 * kKpDim, 1.0f);
  const std::vector<uint8_t> known = {1, 0, 1};
  std::vector<uint8_t> kept = mask_kp(kp, known);
  EXPECT_EQ(kp[kKpDim + 5], 0.0f);
  EXPECT_EQ(kept[kKpDim + 5], 0);
  EXPECT_EQ(kept[5], 1);
  apply_kp_edit(kp, kept, 1, 2, 5, -1);
  EXPECT_EQ(kp[kKpDim + 5], -1.0f);
  EXPECT_EQ(kept[kKpDim + 5], 1);
  EXPECT_EQ(kept[kKpDim + 6], 0);
}

}  // namespace
}  // namespace kpe::joint
