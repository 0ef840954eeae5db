// The joint space's motion representation: the round trip to world joints,
// canonicalisation on hand-built clips (a known facing, a known yaw and
// translation), the 15 fps frames, absent joints, and the one-line errors.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "engine/base/error.h"
#include "engine/joint/motion_representation.h"

namespace {

using namespace kpe::joint;
using kpe::index;
using kpe::Joint;
using kpe::kNumJoints;

constexpr PresentJoints kAll = {true, true, true, true, true, true, true, true, true,
                                true, true, true, true, true, true, true, true};

// A walking-like clip: a body of fixed offsets, turning and travelling.
std::vector<float> clip(int frames, uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::vector<float> body(kNumJoints * 3);
  for (float& v : body) v = u(gen);
  body[3 * index(Joint::left_hip)] = -0.1f;   // hips across x: facing +y at yaw 0
  body[3 * index(Joint::right_hip)] = 0.1f;
  body[3 * index(Joint::left_hip) + 1] = body[3 * index(Joint::right_hip) + 1] = 0.0f;
  std::vector<float> out(static_cast<size_t>(frames) * kNumJoints * 3);
  for (int f = 0; f < frames; ++f) {
    const float yaw = 0.7f + 0.05f * f, c = std::cos(yaw), s = std::sin(yaw);
    const float px = 3.0f + 0.04f * f, py = -2.0f + 0.02f * f, pz = 0.95f + 0.01f * std::sin(0.3f * f);
    for (int j = 0; j < kNumJoints; ++j) {
      const float* b = &body[3 * j];
      float* o = &out[(static_cast<size_t>(f) * kNumJoints + j) * 3];
      o[0] = px + (j ? c * b[0] - s * b[1] : 0.0f) + 0.01f * u(gen);
      o[1] = py + (j ? s * b[0] + c * b[1] : 0.0f) + 0.01f * u(gen);
      o[2] = pz + (j ? b[2] : 0.0f);
    }
  }
  return out;
}

double wrapped(double angle) { return std::remainder(angle, 2 * M_PI); }

TEST(MotionRepresentation, FifteenFpsFramesAreTheEvenOnes) {
  EXPECT_EQ(model_frames(1), 1);
  EXPECT_EQ(model_frames(2), 1);
  EXPECT_EQ(model_frames(3), 2);
  EXPECT_EQ(model_frames(300), 150);
  EXPECT_EQ(model_frames(301), 151);
}

TEST(MotionRepresentation, RoundTripGivesTheEvenFramesWithin1e5) {
  const std::vector<int64_t> offsets = {0, 31, 32, 132};
  std::vector<float> joints = clip(31, 1), b = clip(1, 2), c = clip(100, 3);
  joints.insert(joints.end(), b.begin(), b.end());
  joints.insert(joints.end(), c.begin(), c.end());
  const Representation r = motion_representation(joints, offsets, kAll, "test");
  EXPECT_EQ(r.offsets, (std::vector<int64_t>{0, 16, 17, 67}));
  const std::vector<float> back = joints_from_representation(r.features, r.offsets, r.canonicalisations, kAll, "test");
  for (size_t n = 0; n + 1 < offsets.size(); ++n)
    for (int64_t f = 0; f < r.offsets[n + 1] - r.offsets[n]; ++f)
      for (int k = 0; k < kNumJoints * 3; ++k)
        ASSERT_NEAR(back[(r.offsets[n] + f) * kNumJoints * 3 + k], joints[(offsets[n] + 2 * f) * kNumJoints * 3 + k], 1e-5)
            << "sequence " << n << " frame " << f;
}

TEST(MotionRepresentation, FirstFrameIsAtTheOriginFacingPlusY) {
  // Facing +x: the left hip is at +y of the right one. Canonicalisation turns it a quarter turn.
  std::vector<float> frame(kNumJoints * 3, 0.0f);
  const auto set = [&](Joint j, float x, float y, float z) {
    frame[3 * index(j)] = x, frame[3 * index(j) + 1] = y, frame[3 * index(j) + 2] = z;
  };
  for (int j = 0; j < kNumJoints; ++j) set(static_cast<Joint>(j), 5.0f, 7.0f, 1.0f);
  set(Joint::pelvis, 5.0f, 7.0f, 0.9f);
  set(Joint::left_hip, 5.0f, 7.1f, 0.9f);
  set(Joint::right_hip, 5.0f, 6.9f, 0.9f);
  set(Joint::head, 5.3f, 7.0f, 1.6f);  // 0.3 m ahead of the pelvis, along the facing
  std::vector<float> features(kFeatureDim);
  const Canonicalisation c = encode_clip(frame.data(), 1, kAll, features.data(), "test");
  EXPECT_NEAR(wrapped(c.rotation), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(c.translation[0], 5.0);
  EXPECT_DOUBLE_EQ(c.translation[1], 7.0);
  EXPECT_DOUBLE_EQ(c.translation[2], 0.0);
  EXPECT_NEAR(features[0], 0.0f, 1e-6);  // the pelvis at the origin in x, y; height kept
  EXPECT_NEAR(features[1], 0.0f, 1e-6);
  EXPECT_NEAR(features[2], 0.9f, 1e-6);
  const float* head = &features[3 * index(Joint::head)];
  EXPECT_NEAR(head[0], 0.0f, 1e-6);  // ahead is +y
  EXPECT_NEAR(head[1], 0.3f, 1e-6);
  EXPECT_NEAR(head[2], 0.7f, 1e-6);
  const float* left_hip = &features[3 * index(Joint::left_hip)];
  EXPECT_NEAR(left_hip[0], -0.1f, 1e-6);  // left is -x
  EXPECT_NEAR(left_hip[1], 0.0f, 1e-6);
}

TEST(MotionRepresentation, AYawedAndTranslatedClipHasTheSameFeatures) {
  const int frames = 41;
  const std::vector<float> joints = clip(frames, 4);
  const std::vector<int64_t> offsets = {0, frames};
  const double yaw = 2.3, tx = -11.0, ty = 4.5, tz = 0.25;
  std::vector<float> moved(joints.size());
  for (size_t p = 0; p < joints.size(); p += 3) {
    moved[p] = static_cast<float>(std::cos(yaw) * joints[p] - std::sin(yaw) * joints[p + 1] + tx);
    moved[p + 1] = static_cast<float>(std::sin(yaw) * joints[p] + std::cos(yaw) * joints[p + 1] + ty);
    moved[p + 2] = static_cast<float>(joints[p + 2] + tz);
  }
  const Representation a = motion_representation(joints, offsets, kAll, "test");
  const Representation b = motion_representation(moved, offsets, kAll, "test");
  // The same features, but for the pelvis height, which is kept (moved by tz).
  for (size_t i = 0; i < a.features.size(); ++i)
    ASSERT_NEAR(b.features[i], a.features[i] + (i % kFeatureDim == 2 ? tz : 0.0), 1e-5) << "value " << i;
  // The rotation undoes the yaw (float32 coordinates near 11 m, hips 0.2 m
  // apart: about 1e-6 m / 0.2 m of angle); the translation is the moved first pelvis.
  EXPECT_NEAR(wrapped(b.canonicalisations[0].rotation - a.canonicalisations[0].rotation + yaw), 0.0, 2e-5);
  const double x0 = joints[0], y0 = joints[1];
  EXPECT_NEAR(b.canonicalisations[0].translation[0], std::cos(yaw) * x0 - std::sin(yaw) * y0 + tx, 1e-5);
  EXPECT_NEAR(b.canonicalisations[0].translation[1], std::sin(yaw) * x0 + std::cos(yaw) * y0 + ty, 1e-5);
}

TEST(MotionRepresentation, ShouldersGiveTheFacingWhenTheHipsCoincide) {
  std::vector<float> frame(kNumJoints * 3, 0.0f);
  frame[3 * index(Joint::left_shoulder) + 1] = 0.2f;  // left at +y: facing +x
  frame[3 * index(Joint::right_shoulder) + 1] = -0.2f;
  std::vector<float> features(kFeatureDim);
  EXPECT_NEAR(wrapped(encode_clip(frame.data(), 1, kAll, features.data(), "test").rotation), M_PI / 2, 1e-12);
  frame[3 * index(Joint::left_shoulder) + 1] = frame[3 * index(Joint::right_shoulder) + 1] = 0.0f;
  frame[3 * index(Joint::left_shoulder) + 2] = 0.3f;  // apart only vertically: no facing
  try {
    encode_clip(frame.data(), 1, kAll, features.data(), "clip.h5: sequence 'walk'");
    FAIL() << "a clip without a facing was canonicalised";
  } catch (const kpe::InputError& e) {
    EXPECT_STREQ(e.what(), "clip.h5: sequence 'walk': frame 0: the hips and the shoulders coincide in the horizontal "
                           "plane, so the clip has no facing to canonicalise");
  }
}

TEST(MotionRepresentation, AbsentJointsAreZeroBothWays) {
  PresentJoints kp15 = kAll;
  kp15[index(Joint::left_eye)] = kp15[index(Joint::right_eye)] = false;
  std::vector<float> joints = clip(5, 5);
  const Representation r = motion_representation(joints, std::vector<int64_t>{0, 5}, kp15, "test");
  for (int64_t f = 0; f < 3; ++f)
    for (Joint j : {Joint::left_eye, Joint::right_eye})
      for (int k = 0; k < 3; ++k) EXPECT_EQ(r.features[f * kFeatureDim + 3 * index(j) + k], 0.0f);
  const std::vector<float> back = joints_from_representation(r.features, r.offsets, r.canonicalisations, kp15, "test");
  for (int64_t f = 0; f < 3; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(back[(f * kNumJoints + index(Joint::left_eye)) * 3 + k], 0.0f);
}

void expect_input_error(const std::function<void()>& f, const std::string& message) {
  try {
    f();
    FAIL() << "accepted; expected: " << message;
  } catch (const kpe::InputError& e) {
    EXPECT_EQ(e.what(), message);
  }
}

TEST(MotionRepresentation, BadInputIsOneLine) {
  const std::vector<float> joints = clip(4, 6);
  const auto encode = [&](std::vector<int64_t> offsets) {
    return [=] { motion_representation(joints, offsets, kAll, "c.h5"); };
  };
  expect_input_error(encode({1, 4}), "c.h5: joints' offsets must start at 0 (2 given)");
  expect_input_error(encode({0, 2, 2, 4}), "c.h5: sequence 1: no frames (joints' offsets 2 to 2)");
  expect_input_error(encode({0, 3}), "c.h5: joints' offsets end at frame 3, but there are 4 frames");
  expect_input_error([&] { motion_representation(std::vector<float>(5), std::vector<int64_t>{0, 0}, kAll, "c.h5"); },
                     "c.h5: joints must be [frames, 17, 3] (5 values given)");
  const Representation r = motion_representation(joints, std::vector<int64_t>{0, 4}, kAll, "c.h5");
  expect_input_error([&] { joints_from_representation(r.features, r.offsets, {}, kAll, "z.h5"); },
                     "z.h5: 0 canonicalisations for 1 sequences");
  expect_input_error([&] { joints_from_representation(std::vector<float>(50), std::vector<int64_t>{0, 1}, r.canonicalisations, kAll, "z.h5"); },
                     "z.h5: features must be [frames, 51] (50 values given)");
  std::vector<Canonicalisation> nan = r.canonicalisations;
  nan[0].rotation = NAN;
  expect_input_error([&] { joints_from_representation(r.features, r.offsets, nan, kAll, "z.h5"); },
                     "z.h5: sequence 0: its rotation or translation is not finite");
}

}  // namespace
