// HumanML3D feature recovery (recover_from_ric) on feature rows with a
// closed-form answer, the forward root and ric features of joints with a
// closed-form answer, and the round trip on the real sample clips.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/base/error.h"
#include "engine/import/humanml3d_features.h"
#include "engine/io/npy.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::kHumanml3dJoints;
using kpe::kHumanml3dRootRicWidth;

constexpr int kJ = kHumanml3dJoints;

// Feature rows [frames, 263] whose every row has the same root and ric
// columns: yaw velocity `omega`, root-frame velocity (0, v) in x, z, root
// height `height`, and `ric` for joints 1..21.
std::vector<float> constant_features(int64_t frames, float omega, float v, float height,
                                     const std::vector<float>& ric) {
  std::vector<float> d(static_cast<size_t>(frames) * kpe::kHumanml3dFeatureWidth, 123.0f);
  for (int64_t t = 0; t < frames; ++t) {
    float* row = d.data() + t * kpe::kHumanml3dFeatureWidth;
    row[0] = omega;
    row[1] = 0.0f;
    row[2] = v;
    row[3] = height;
    for (int i = 0; i < (kJ - 1) * 3; ++i) row[4 + i] = ric[i];
  }
  return d;
}

// ric of joint j: (0.01 j, 0.02 j, -0.015 j), distinct per joint.
std::vector<float> simple_ric() {
  std::vector<float> ric;
  for (int j = 1; j < kJ; ++j) {
    ric.push_back(0.01f * j);
    ric.push_back(0.02f * j);
    ric.push_back(-0.015f * j);
  }
  return ric;
}

TEST(Humanml3dRecover, NoTurnWalksStraightAlongZ) {
  const int64_t T = 30;
  const float v = 0.05f, h = 0.9f;
  const std::vector<float> ric = simple_ric();
  const std::vector<float> joints =
      kpe::recover_from_ric(constant_features(T, 0.0f, v, h, ric).data(), T, kpe::kHumanml3dFeatureWidth);
  ASSERT_EQ(joints.size(), static_cast<size_t>(T * kJ * 3));
  for (int64_t t = 0; t < T; ++t) {
    const float* p = joints.data() + t * kJ * 3;
    EXPECT_NEAR(p[0], 0.0, 1e-6);
    EXPECT_NEAR(p[1], h, 1e-6);
    EXPECT_NEAR(p[2], v * t, 1e-5);  // frame t has moved by t velocities
    for (int j = 1; j < kJ; ++j) {
      EXPECT_NEAR(p[j * 3 + 0], ric[(j - 1) * 3 + 0], 1e-6);
      EXPECT_NEAR(p[j * 3 + 1], ric[(j - 1) * 3 + 1], 1e-6);
      EXPECT_NEAR(p[j * 3 + 2], ric[(j - 1) * 3 + 2] + v * t, 1e-5);
    }
  }
}

// Constant yaw rate omega (a half angle, so the body turns by theta = 2
// omega per frame) and forward speed v: the root steps by v along the facing
// direction, which at frame k is rotated by -k theta about +y. The steps sum
// to a regular polygon inscribed in a circle of radius R = v / (2 sin(theta / 2))
// about (-R cos(theta / 2), -R sin(theta / 2)); frame t sits at the angle
// (t + 1/2) theta on it.
struct Circle {
  double theta, radius, cx, cz;
  Circle(double omega, double v)
      : theta(2 * omega), radius(v / (2 * std::sin(omega))), cx(-radius * std::cos(omega)),
        cz(-radius * std::sin(omega)) {}
  double x(int64_t t) const { return cx + radius * std::cos((t + 0.5) * theta); }
  double z(int64_t t) const { return cz + radius * std::sin((t + 0.5) * theta); }
};

TEST(Humanml3dRecover, ConstantTurnRateTracesACircle) {
  const int64_t T = 240;  // 240 * 0.06 rad: more than two full turns
  const double omega = 0.03, v = 0.04, h = 0.85;
  const Circle circle(omega, v);
  std::vector<float> ric(static_cast<size_t>(kJ - 1) * 3, 0.0f);
  ric[0] = 0.3f;   // joint 1: 0.3 m to the root's +x, 0.5 m high
  ric[1] = 0.5f;
  const std::vector<float> joints = kpe::recover_from_ric(
      constant_features(T, static_cast<float>(omega), static_cast<float>(v), static_cast<float>(h), ric).data(), T,
      kpe::kHumanml3dFeatureWidth);
  for (int64_t t = 0; t < T; ++t) {
    const float* p = joints.data() + t * kJ * 3;
    EXPECT_NEAR(p[0], circle.x(t), 2e-5) << t;
    EXPECT_NEAR(p[1], h, 1e-6);
    EXPECT_NEAR(p[2], circle.z(t), 2e-5) << t;
    EXPECT_NEAR(std::hypot(p[0] - circle.cx, p[2] - circle.cz), circle.radius, 2e-5);
    // The root frame's +x turned by -t theta about +y: (cos t theta, sin t theta).
    EXPECT_NEAR(p[3] - p[0], 0.3 * std::cos(t * circle.theta), 1e-5);
    EXPECT_NEAR(p[4], 0.5, 1e-6);
    EXPECT_NEAR(p[5] - p[2], 0.3 * std::sin(t * circle.theta), 1e-5);
  }
}

TEST(Humanml3dRecover, ReadsOnlyTheRootAndRicColumns) {
  const int64_t T = 5;
  const std::vector<float> full = constant_features(T, 0.1f, 0.02f, 1.0f, simple_ric());
  std::vector<float> narrow;
  for (int64_t t = 0; t < T; ++t)
    narrow.insert(narrow.end(), full.begin() + t * kpe::kHumanml3dFeatureWidth,
                  full.begin() + t * kpe::kHumanml3dFeatureWidth + kHumanml3dRootRicWidth);
  EXPECT_EQ(kpe::recover_from_ric(full.data(), T, kpe::kHumanml3dFeatureWidth),
            kpe::recover_from_ric(narrow.data(), T, kHumanml3dRootRicWidth));
  EXPECT_THROW(kpe::recover_from_ric(narrow.data(), T, kHumanml3dRootRicWidth - 1), kpe::InputError);
}

TEST(Humanml3dRecover, DenormalizeUndoesMeanAndStd) {
  std::vector<float> d{1.0f, -2.0f, 0.5f, 4.0f};  // 2 rows of 2 columns
  const std::vector<float> mean{10.0f, 20.0f}, std{2.0f, 0.25f};
  kpe::denormalize_features(d, 2, mean, std);
  EXPECT_EQ(d, (std::vector<float>{12.0f, 19.5f, 11.0f, 21.0f}));
  EXPECT_THROW(kpe::denormalize_features(d, 2, mean, std::vector<float>{1.0f}), kpe::InputError);
}

// A body whose hips and shoulders make it face +z when unturned (left is +x
// in SMPL), with distinct offsets for every other joint; root 0.9 m high.
std::vector<kpe_test::Vec> local_body() {
  std::vector<kpe_test::Vec> b(kJ);
  for (int j = 0; j < kJ; ++j) b[j] = {0.013 * j - 0.12, 0.9 + 0.03 * (j % 7) - 0.1, 0.021 * (j % 5) - 0.04};
  b[0] = {0.0, 0.9, 0.0};
  b[1] = {0.1, 0.85, 0.01};     // left hip
  b[2] = {-0.1, 0.85, 0.01};    // right hip
  b[16] = {0.17, 1.35, 0.02};   // left shoulder
  b[17] = {-0.17, 1.35, 0.02};  // right shoulder
  return b;
}

// Rotation by phi about +y: (x, z) -> (x cos + z sin, -x sin + z cos).
kpe_test::Vec yaw(const kpe_test::Vec& p, double phi) {
  return {p[0] * std::cos(phi) + p[2] * std::sin(phi), p[1], -p[0] * std::sin(phi) + p[2] * std::cos(phi)};
}

// The body on the circle: turned by -t theta, root at the circle's frame t.
std::vector<float> body_on_circle(int64_t frames, double omega, double v) {
  const Circle circle(omega, v);
  const std::vector<kpe_test::Vec> body = local_body();
  std::vector<float> joints;
  for (int64_t t = 0; t < frames; ++t)
    for (const kpe_test::Vec& p : body) {
      const kpe_test::Vec w = yaw(p, -t * circle.theta);
      joints.push_back(static_cast<float>(w[0] + circle.x(t)));
      joints.push_back(static_cast<float>(w[1]));
      joints.push_back(static_cast<float>(w[2] + circle.z(t)));
    }
  return joints;
}

TEST(Humanml3dFeatures, BodyOnACircleHasConstantRootFeatures) {
  const int64_t T = 240;  // turns past the half angle's +-pi/2 fold several times
  const double omega = 0.03, v = 0.04;
  const std::vector<float> joints = body_on_circle(T, omega, v);
  const std::vector<float> d = kpe::root_ric_features(joints.data(), T);
  ASSERT_EQ(d.size(), static_cast<size_t>((T - 1) * kHumanml3dRootRicWidth));
  const std::vector<kpe_test::Vec> body = local_body();
  for (int64_t t = 0; t + 1 < T; ++t) {
    const float* row = d.data() + t * kHumanml3dRootRicWidth;
    EXPECT_NEAR(row[0], omega, 1e-5) << t;
    EXPECT_NEAR(row[1], 0.0, 1e-5) << t;
    EXPECT_NEAR(row[2], v, 1e-5) << t;
    EXPECT_NEAR(row[3], 0.9, 1e-6);
    for (int j = 1; j < kJ; ++j)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(row[4 + (j - 1) * 3 + c], body[j][c], 1e-5) << t << " " << j;
  }
  EXPECT_THROW(kpe::root_ric_features(joints.data(), 1), kpe::InputError);
}

// recover(features(J)) against J turned and shifted as HumanML3D's pipeline
// puts it: frame 0's root at x = z = 0, facing +z (the root quaternion of
// frame 0 applied to J - root_xz(0)); the last frame has no features.
void expect_round_trip(const std::vector<float>& joints, int64_t frames, double tolerance) {
  const std::vector<float> d = kpe::root_ric_features(joints.data(), frames);
  const std::vector<float> back = kpe::recover_from_ric(d.data(), frames - 1, kHumanml3dRootRicWidth);
  ASSERT_EQ(back.size(), static_cast<size_t>((frames - 1) * kJ * 3));
  // Frame 0's forward = y x across, turned into +z by the angle atan2(-fx, fz).
  auto at = [&](int j, int c) { return static_cast<double>(joints[j * 3 + c]); };
  const double ax = at(2, 0) - at(1, 0) + at(17, 0) - at(16, 0);
  const double az = at(2, 2) - at(1, 2) + at(17, 2) - at(16, 2);
  const double turn = std::atan2(-az, -ax);  // forward = (az, 0, -ax)
  double worst = 0.0;
  for (int64_t t = 0; t + 1 < frames; ++t)
    for (int j = 0; j < kJ; ++j) {
      const size_t k = (t * kJ + j) * 3;
      const kpe_test::Vec expected =
          yaw({joints[k] - at(0, 0), joints[k + 1], joints[k + 2] - at(0, 2)}, turn);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(back[k + c] - expected[c]));
    }
  EXPECT_LT(worst, tolerance);
}

TEST(Humanml3dFeatures, RoundTripOfABodyOnACircle) {
  const int64_t T = 240;
  const std::vector<float> joints = body_on_circle(T, 0.03, 0.04);
  expect_round_trip(joints, T, 1e-6);
}

TEST(Humanml3dFeatures, RoundTripOfTheSampleClips) {
  const auto paths = kpe_test::humanml3d_samples();
  if (paths.empty()) GTEST_SKIP() << "no HumanML3D samples under " << kpe_test::shared_dir();
  for (const auto& path : paths) {
    SCOPED_TRACE(path.string());
    const auto clip = kpe::read_npy_file<float>(path.string());
    ASSERT_EQ(clip.shape.size(), 3u);
    ASSERT_EQ(clip.shape[1], kJ);
    expect_round_trip(clip.data, clip.shape[0], 1e-6);
  }
}

}  // namespace
