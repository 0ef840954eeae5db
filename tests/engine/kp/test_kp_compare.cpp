// The CPU-vs-device comparison behind `kpe verify` and the Vulkan tests, on
// hand-made rows: which differences count, and per which type.
#include <gtest/gtest.h>

#include <vector>

#include "engine/kp/kp_compare.h"

namespace kpe {
namespace {

struct Rows {
  std::vector<int8_t> kp = std::vector<int8_t>(2 * kNumPhrases, 0);
  std::vector<float> indicators = std::vector<float>(2 * kNumPhrases, 0.0f);
};

KpComparison compare(const Rows& ref, const Rows& other) {
  return compare_kp(Catalog::get(Profile::paper), 1e-4, 2, ref.kp.data(), ref.indicators.data(),
                    other.kp.data(), other.indicators.data());
}

TEST(KpCompare, IdenticalRowsAgree) {
  const Rows a;
  const KpComparison c = compare(a, a);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.types[static_cast<int>(PhraseType::prpp)].cells, 2 * 242);
  EXPECT_EQ(c.types[static_cast<int>(PhraseType::gvp)].cells, 2 * 3);
}

TEST(KpCompare, ADifferenceNearTheThresholdIsAllowed) {
  Rows ref, other;
  // Column 0 (pp) of frame 1: the reference sits 5e-7 above the threshold.
  ref.indicators[kNumPhrases] = 1e-4f + 5e-7f;
  ref.kp[kNumPhrases] = 1;
  other.indicators[kNumPhrases] = 1e-4f - 1e-7f;
  const KpComparison c = compare(ref, other);
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.types[static_cast<int>(PhraseType::pp)].differing, 1);
  EXPECT_EQ(c.types[static_cast<int>(PhraseType::pp)].differing_outside, 0);
  EXPECT_NEAR(c.types[static_cast<int>(PhraseType::pp)].max_indicator_diff, 6e-7, 1e-9);
}

TEST(KpCompare, ADifferenceFarFromTheThresholdFails) {
  Rows ref, other;
  // Column 381 (lap, left arm) of frame 0: clearly -1 in the reference.
  ref.indicators[381] = -0.01f;
  ref.kp[381] = -1;
  other.indicators[381] = -0.01f;
  const KpComparison c = compare(ref, other);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.types[static_cast<int>(PhraseType::lap)].differing_outside, 1);
  for (PhraseType t : {PhraseType::pp, PhraseType::pdp, PhraseType::prpp, PhraseType::lop, PhraseType::gvp})
    EXPECT_EQ(c.types[static_cast<int>(t)].differing, 0);
}

TEST(KpCompare, AddAccumulates) {
  Rows ref, other;
  ref.kp[389] = 1;
  ref.indicators[389] = 0.5f;
  KpComparison total = compare(ref, other);
  total.add(compare(ref, other));
  EXPECT_EQ(total.types[static_cast<int>(PhraseType::gvp)].differing_outside, 2);
  EXPECT_EQ(total.types[static_cast<int>(PhraseType::gvp)].cells, 12);
  EXPECT_DOUBLE_EQ(total.types[static_cast<int>(PhraseType::gvp)].max_indicator_diff, 0.5);
}

}  // namespace
}  // namespace kpe
