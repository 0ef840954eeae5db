// The Vulkan extraction kernels against the CPU reference (ncnn-style: fixed
// seeds, odd and tiny shapes, edge cases). Classes may differ only where the
// CPU indicator lies within 1e-6 of the threshold; indicators agree within
// 1e-5.
#include <gtest/gtest.h>

#include <random>

#include "engine/kp/extract_cpu.h"
#include "engine/kp/kp_compare.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/skeleton.h"
#include "engine/motion/synthetic_motion.h"
#include "host/extract/vulkan_extractor.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe {
namespace {

struct Extraction {
  std::vector<int8_t> kp;
  std::vector<float> indicators;
};

Extraction run(Extractor& extractor, const MotionBatch& batch) {
  const size_t cells = static_cast<size_t>(batch.frames()) * kNumPhrases;
  Extraction e{std::vector<int8_t>(cells, 7), std::vector<float>(cells, 7.0f)};
  extractor.extract(view_of(batch), {e.kp.data(), e.indicators.data()});
  return e;
}

class VulkanExtract : public vk::testing::VulkanTest {
 protected:
  // Runs both paths and checks the agreement rules; returns the comparison.
  KpComparison expect_agreement(const MotionBatch& batch, ExtractSettings settings,
                                int64_t max_frames_per_dispatch = 0,
                                VulkanExtractor::ClassStore store = VulkanExtractor::ClassStore::best) {
    ThreadPool pool(2);
    CpuExtractor cpu(settings, pool);
    VulkanExtractor gpu(context(), settings, max_frames_per_dispatch, store);
    const Extraction ref = run(cpu, batch), got = run(gpu, batch);
    const KpComparison c = compare_kp(Catalog::get(settings.profile), settings.threshold, batch.frames(),
                                      ref.kp.data(), ref.indicators.data(), got.kp.data(),
                                      got.indicators.data());
    for (int t = 0; t < kNumPhraseTypes; ++t) {
      EXPECT_EQ(c.types[t].differing_outside, 0) << "type " << type_id(static_cast<PhraseType>(t));
      EXPECT_LT(c.types[t].max_indicator_diff, 1e-5) << "type " << type_id(static_cast<PhraseType>(t));
    }
    return c;
  }
};

ExtractSettings settings_for(Profile profile, double threshold = -1) {
  return {profile, threshold > 0 ? threshold : default_threshold(profile), {}};
}

MotionBatch random_batch(int sequences, int min_frames, int max_frames, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> length(min_frames, max_frames);
  std::uniform_real_distribution<float> coord(-1.0f, 1.0f);
  MotionBatch batch;
  for (int n = 0; n < sequences; ++n) {
    std::vector<float> joints(static_cast<size_t>(length(rng)) * kNumJoints * 3);
    for (float& v : joints) v = coord(rng);
    batch.append("random_" + std::to_string(n), joints);
  }
  return batch;
}

MotionBatch static_batch(int frames) {
  const std::vector<float> walk = synthetic_walk(1, 3);
  std::vector<float> joints;
  for (int f = 0; f < frames; ++f) joints.insert(joints.end(), walk.begin(), walk.end());
  MotionBatch batch;
  batch.append("static", joints);
  return batch;
}

TEST_F(VulkanExtract, RandomJointsBothProfiles) {
  const MotionBatch batch = random_batch(150, 2, 60, 11);
  for (Profile p : {Profile::paper, Profile::official}) expect_agreement(batch, settings_for(p));
}

TEST_F(VulkanExtract, Int32ClassStoreKernels) {
  // The kernels for devices without shaderInt64 store one class word at a time.
  const MotionBatch batch = synthetic_corpus({24, 2, 200, 13});
  for (Profile p : {Profile::paper, Profile::official})
    expect_agreement(batch, settings_for(p), 700, VulkanExtractor::ClassStore::int32);
}

TEST_F(VulkanExtract, ClassStoreVariantFollowsTheDevice) {
  const bool int64 = context().info().features.shader_int64;
  VulkanExtractor best(context(), settings_for(Profile::paper));
  EXPECT_EQ(best.kernel_variant(), int64 ? "kp_extract_paper_int64" : "kp_extract_paper_int32");
  VulkanExtractor forced(context(), settings_for(Profile::official), 0, VulkanExtractor::ClassStore::int32);
  EXPECT_EQ(forced.kernel_variant(), "kp_extract_official_int32");
}

TEST_F(VulkanExtract, SyntheticWalkersSeveralThresholds) {
  const MotionBatch batch = synthetic_corpus({64, 30, 300, 5});
  for (double threshold : {1e-4, 1e-3, 0.02}) {
    expect_agreement(batch, settings_for(Profile::paper, threshold));
    expect_agreement(batch, settings_for(Profile::official, threshold));
  }
}

TEST_F(VulkanExtract, StaticPoseGivesExactZeroMotion) {
  const MotionBatch batch = static_batch(40);
  VulkanExtractor gpu(context(), settings_for(Profile::paper));
  const Extraction got = run(gpu, batch);
  const Catalog& catalog = Catalog::get(Profile::paper);
  for (int64_t f = 0; f < batch.frames(); ++f)
    for (int c = 0; c < kNumPhrases; ++c) {
      const PhraseType t = catalog[c].type;
      if (t == PhraseType::prpp || t == PhraseType::lop) continue;
      ASSERT_EQ(got.indicators[f * kNumPhrases + c], 0.0f) << catalog[c].id() << " frame " << f;
      ASSERT_EQ(got.kp[f * kNumPhrases + c], 0) << catalog[c].id() << " frame " << f;
    }
  expect_agreement(batch, settings_for(Profile::paper));
}

TEST_F(VulkanExtract, MotionNearTheThreshold) {
  // The left wrist rises by the threshold per frame, give or take 1e-7: the
  // CPU indicator sits within the 1e-6 margin, where either class is allowed,
  // so only the indicators are compared strictly.
  std::vector<float> joints = static_batch(50).joints;
  for (int f = 0; f < 50; ++f)
    joints[(f * kNumJoints + index(Joint::left_wrist)) * 3 + 2] += static_cast<float>(f * (1e-4 + (f % 3 - 1) * 1e-7));
  MotionBatch batch;
  batch.append("near_threshold", joints);
  expect_agreement(batch, settings_for(Profile::paper));
}

TEST_F(VulkanExtract, UnavailableColumnsAreZero) {
  ExtractSettings settings = settings_for(Profile::paper);
  settings.available = phrase_availability(skeleton_by_name("humanml3d"), Catalog::get(Profile::paper));
  const MotionBatch batch = synthetic_corpus({8, 10, 40, 9});
  VulkanExtractor gpu(context(), settings);
  const Extraction got = run(gpu, batch);
  int unavailable = 0;
  for (int c = 0; c < kNumPhrases; ++c) {
    if (settings.available[c]) continue;
    ++unavailable;
    for (int64_t f = 0; f < batch.frames(); ++f) {
      ASSERT_EQ(got.kp[f * kNumPhrases + c], 0);
      ASSERT_EQ(got.indicators[f * kNumPhrases + c], 0.0f);
    }
  }
  EXPECT_GT(unavailable, 0);
  expect_agreement(batch, settings);
}

TEST_F(VulkanExtract, TwoFrameSequences) {
  expect_agreement(random_batch(300, 2, 2, 21), settings_for(Profile::paper));
}

TEST_F(VulkanExtract, ManyTinySequences) {
  const MotionBatch batch = random_batch(20000, 2, 4, 23);
  expect_agreement(batch, settings_for(Profile::official));
}

TEST_F(VulkanExtract, BatchSplitAcrossDispatches) {
  // 1,000-frame dispatches cut most sequences, so pieces with halo frames on
  // either side are exercised, including a 2-frame sequence cut in two.
  const MotionBatch batch = synthetic_corpus({40, 2, 700, 31});
  expect_agreement(batch, settings_for(Profile::paper), 1000);
  VulkanExtractor gpu(context(), settings_for(Profile::paper), 1000);
  run(gpu, batch);
  EXPECT_GT(gpu.last_times().dispatches, batch.frames() / 1000);
  MotionBatch pairs = random_batch(7, 2, 2, 33);
  expect_agreement(pairs, settings_for(Profile::paper), 3);
  expect_agreement(pairs, settings_for(Profile::paper), 1);
}

TEST_F(VulkanExtract, OneVeryLongSequence) {
  // 300,000 frames: more than one dispatch's binding range with indicators.
  MotionBatch batch;
  batch.append("long", synthetic_walk(300000, 41));
  VulkanExtractor gpu(context(), settings_for(Profile::paper));
  EXPECT_LT(gpu.max_frames_per_dispatch(), batch.frames());
  expect_agreement(batch, settings_for(Profile::paper));
}

TEST_F(VulkanExtract, RepeatedExtractReusesTheExtractor) {
  const MotionBatch a = random_batch(10, 2, 30, 51), b = synthetic_corpus({5, 50, 80, 52});
  VulkanExtractor gpu(context(), settings_for(Profile::paper));
  ThreadPool single(1);
  CpuExtractor cpu(settings_for(Profile::paper), single);
  for (const MotionBatch* batch : {&a, &b, &a}) {
    const Extraction ref = run(cpu, *batch), got = run(gpu, *batch);
    const KpComparison c = compare_kp(Catalog::get(Profile::paper), 1e-4, batch->frames(), ref.kp.data(),
                                      ref.indicators.data(), got.kp.data(), got.indicators.data());
    EXPECT_TRUE(c.ok());
  }
}

TEST_F(VulkanExtract, ClassesOnlyWithoutIndicators) {
  const MotionBatch batch = synthetic_corpus({16, 30, 120, 61});
  ThreadPool single(1);
  CpuExtractor cpu(settings_for(Profile::paper), single);
  VulkanExtractor gpu(context(), settings_for(Profile::paper));
  const size_t cells = static_cast<size_t>(batch.frames()) * kNumPhrases;
  std::vector<int8_t> kp(cells);
  gpu.extract(view_of(batch), {kp.data(), nullptr});
  const Extraction ref = run(cpu, batch);
  int64_t differing = 0;
  for (size_t i = 0; i < cells; ++i) {
    if (kp[i] == ref.kp[i]) continue;
    ++differing;
    EXPECT_LE(std::abs(std::abs(ref.indicators[i]) - 1e-4), 1e-6) << "cell " << i;
  }
  EXPECT_LT(differing, static_cast<int64_t>(cells / 10000 + 1));
}

TEST_F(VulkanExtract, SingleFrameSequenceIsRejected) {
  MotionBatch batch;
  batch.append("one_frame", synthetic_walk(1, 1));
  VulkanExtractor gpu(context(), settings_for(Profile::paper));
  std::vector<int8_t> kp(kNumPhrases);
  EXPECT_THROW(gpu.extract(view_of(batch), {kp.data(), nullptr}), Error);
}

}  // namespace
}  // namespace kpe
