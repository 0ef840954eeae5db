// Run amplitudes of constructed motions with known answers, from the
// indicators of both extractors (the CPU path and Vulkan, lavapipe in CI):
// a wrist raised 40 cm over 20 frames, a knee bent by 60 degrees, a walk of
// 3 m, a wrist held above the head by a known margin. Within 1e-4: the
// device computes in float32 and agrees with the CPU within 1e-5 a frame
// (test_vulkan_extract), and a run sums 20 to 60 of them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "engine/base/thread_pool.h"
#include "engine/kp/extract_cpu.h"
#include "engine/kpg/run_amplitude.h"
#include "host/extract/vulkan_extractor.h"
#include "tests/support/standing_pose.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe {
namespace {

using kpe_test::Pose;
using kpe_test::standing_pose;

int column_of(const std::string& id) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  for (int c = 0; c < catalog.size(); ++c)
    if (catalog[c].id() == id) return c;
  ADD_FAILURE() << "no column " << id;
  return 0;
}

// 10 still frames, then `moving` frames of `step(pose, k)` (k = 1..moving,
// the pose after k steps), then 10 frames held.
template <class Step>
std::vector<Pose> motion(int moving, Step step) {
  std::vector<Pose> poses(10, standing_pose());
  for (int k = 1; k <= moving; ++k) {
    Pose p = standing_pose();
    step(p, k);
    poses.push_back(p);
  }
  for (int k = 0; k < 10; ++k) poses.push_back(poses.back());
  return poses;
}

// The runs of one column of an extracted motion.
std::vector<AmplitudeRun> column_runs(Extractor& extractor, const std::vector<Pose>& poses, const std::string& id,
                                      double margin = 0.0) {
  MotionBatch batch;
  batch.append("constructed", kpe_test::joints_of(poses));
  const size_t cells = static_cast<size_t>(batch.frames()) * kNumPhrases;
  std::vector<int8_t> kp(cells);
  std::vector<float> indicators(cells);
  extractor.extract(view_of(batch), {kp.data(), indicators.data()});
  const int column = column_of(id);
  AmplitudeRunTracker tracker(Catalog::get(Profile::paper)[column].type, margin);
  std::vector<AmplitudeRun> runs;
  for (int64_t f = 0; f < batch.frames(); ++f)
    if (auto r = tracker.feed(f, kp[f * kNumPhrases + column], indicators[f * kNumPhrases + column]))
      runs.push_back(*r);
  if (auto r = tracker.finish(batch.frames())) runs.push_back(*r);
  return runs;
}

void expect_known_amplitudes(Extractor& extractor) {
  SCOPED_TRACE(extractor.device_name());
  // The right wrist rises 2 cm a frame on frames 10..29: 40 cm.
  const auto raise = motion(20, [](Pose& p, int k) { p[index(Joint::right_wrist)][2] += 0.02f * k; });
  auto runs = column_runs(extractor, raise, "pp:right_wrist:ud");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].sign, 1);
  EXPECT_EQ(runs[0].frames, (FrameRange{10, 29}));
  EXPECT_NEAR(runs[0].amplitude, 0.40, 1e-4);

  // The left shank turns about the knee by 3 degrees a frame on frames
  // 10..29: the knee angle changes by 60 degrees.
  const auto bend = motion(20, [](Pose& p, int k) {
    const double a = k * 3.0 * std::numbers::pi / 180.0;
    const auto& knee = p[index(Joint::left_knee)];
    auto& foot = p[index(Joint::left_foot)];
    const double shank = knee[2] - foot[2];
    foot[1] = static_cast<float>(knee[1] - shank * std::sin(a));
    foot[2] = static_cast<float>(knee[2] - shank * std::cos(a));
  });
  runs = column_runs(extractor, bend, "lap:left_leg");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].frames, (FrameRange{10, 29}));
  EXPECT_NEAR(runs[0].amplitude, std::numbers::pi / 3, 1e-4);

  // The whole body moves forward 5 cm a frame over 60 frames: 3 m. The
  // velocity is a forward difference, so the run is frames 9..68.
  const auto walk = motion(60, [](Pose& p, int k) {
    for (auto& j : p) j[1] += 0.05f * k;
  });
  runs = column_runs(extractor, walk, "gvp:fb");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].sign, 1);
  EXPECT_EQ(runs[0].frames, (FrameRange{9, 68}));
  EXPECT_NEAR(runs[0].amplitude, 3.0, 1e-4);

  // The left wrist rises from 20 cm below the head (1.7 m) at 1 cm a frame
  // on frames 10..49 to 20 cm above it: level with the head at frame 29.
  // Taken with a margin of 5.5 cm, it is below the head by at least that on
  // frames 0..23 (6 cm at frame 23), above it on frames 35..59 (6 cm at 35).
  std::vector<Pose> from_below = motion(40, [](Pose& p, int k) { p[index(Joint::left_wrist)][2] = 1.5f + 0.01f * k; });
  for (int f = 0; f < 10; ++f) from_below[f][index(Joint::left_wrist)][2] = 1.5f;
  runs = column_runs(extractor, from_below, "prpp:left_wrist:head:ud", 0.055);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].sign, -1);
  EXPECT_EQ(runs[0].frames, (FrameRange{0, 23}));
  EXPECT_NEAR(runs[0].amplitude, 0.06, 1e-5);
  EXPECT_EQ(runs[1].sign, 1);
  EXPECT_EQ(runs[1].frames, (FrameRange{35, 59}));
  EXPECT_NEAR(runs[1].amplitude, 0.06, 1e-5);
  // Without a margin, the sign runs: their smallest |indicator| is next to
  // the crossing (frames 28 and 30, 1 cm from the head).
  runs = column_runs(extractor, from_below, "prpp:left_wrist:head:ud");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].frames, (FrameRange{0, 28}));
  EXPECT_NEAR(runs[0].amplitude, 0.01, 1e-5);
  EXPECT_EQ(runs[1].frames, (FrameRange{30, 59}));
  EXPECT_NEAR(runs[1].amplitude, 0.01, 1e-5);
}

ExtractSettings paper() { return {Profile::paper, default_threshold(Profile::paper), {}}; }

TEST(AmplitudeDevices, CpuExtractor) {
  ThreadPool pool(2);
  CpuExtractor cpu(paper(), pool);
  expect_known_amplitudes(cpu);
}

using AmplitudeVulkan = vk::testing::VulkanTest;

TEST_F(AmplitudeVulkan, VulkanExtractor) {
  VulkanExtractor gpu(context(), paper());
  expect_known_amplitudes(gpu);
}

}  // namespace
}  // namespace kpe
