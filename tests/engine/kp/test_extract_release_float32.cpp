// The official profile computes the limb angle and the pair projection in
// the released code's float32 arithmetic (engine/kp/release_float32.h):
// arccos(<v, a / |a|> / (|v| + 1e-8)) and <d, normalize(1, 1, 1)>, each
// rounded to float32 step by step, then differenced in float32. Two-frame
// poses whose change lies within float32 rounding of the threshold show it:
// the exact change (float64, computed here) is on one side, the release's
// on the other. The release's classes were read from its JOI2KP (torch
// 1.13) on these very poses.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "engine/kp/catalog.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Joint;
using kpe::Profile;
using Joints = std::array<std::array<float, 3>, kpe::kNumJoints>;

// A standing body, metres, z up; the left wrist is what the cases move.
Joints standing() {
  return {{{0.0f, 0.0f, 0.949999988f},      {-0.100000001f, 0.0f, 0.899999976f},
           {0.100000001f, 0.0f, 0.899999976f}, {-0.100000001f, 0.0199999996f, 0.5f},
           {0.100000001f, 0.0199999996f, 0.5f}, {-0.100000001f, 0.100000001f, 0.0500000007f},
           {0.100000001f, 0.100000001f, 0.0500000007f}, {0.0f, 0.0f, 1.45000005f},
           {-0.180000007f, 0.0f, 1.39999998f}, {0.180000007f, 0.0f, 1.39999998f},
           {0.0f, 0.0f, 1.60000002f},          {-0.200000003f, 0.0500000007f, 1.12f},
           {0.200000003f, 0.0500000007f, 1.12f}, {-0.209999993f, 0.100000001f, 0.860000014f},
           {0.209999993f, 0.100000001f, 0.860000014f}, {-0.0299999993f, 0.0799999982f, 1.62f},
           {0.0299999993f, 0.0799999982f, 1.62f}}};
}

struct D3 {
  double x, y, z;
};
D3 at(const Joints& p, Joint j) {
  const auto& v = p[kpe::index(j)];
  return {v[0], v[1], v[2]};
}
D3 sub(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double exact_angle(D3 v, D3 a) { return std::acos(dot(v, a) / std::sqrt(dot(v, v) * dot(a, a))); }

// Classes of `column` on the two-frame sequence (first, second): frame 0
// copies frame 1's change.
int official_class(const Joints& first, const Joints& second, int column) {
  std::vector<float> joints;
  for (const Joints* p : {&first, &second})
    for (const auto& j : *p) joints.insert(joints.end(), j.begin(), j.end());
  kpe::MotionBatch batch;
  batch.append("case", joints);
  const kpe_test::KpResult r = kpe_test::run_cpu(batch, Profile::official);
  EXPECT_EQ(r.cls(0, column), r.cls(1, column));
  return r.cls(1, column);
}

// A nearly straight left arm (3.123 rad at the elbow) bends as the wrist
// moves 0.33 mm: the exact angle changes by -0.000999016 (class 0); the
// release's float32 arccos, ill-conditioned this close to pi, by more
// than 1e-3 (class -1).
TEST(ReleaseFloat32, LimbAngleOfANearlyStraightArm) {
  Joints before = standing(), after;
  before[kpe::index(Joint::left_wrist)] = {-0.215000004f, 0.100499995f, 0.854000032f};
  after = before;
  after[kpe::index(Joint::left_wrist)][0] = -0.214668259f;
  auto angle = [](const Joints& p) {
    return exact_angle(sub(at(p, Joint::left_wrist), at(p, Joint::left_elbow)),
                       sub(at(p, Joint::left_shoulder), at(p, Joint::left_elbow)));
  };
  const double exact = angle(after) - angle(before);
  ASSERT_LT(std::fabs(exact), 1e-3) << exact;
  ASSERT_GT(std::fabs(exact), 1e-3 - 1e-6) << exact;
  EXPECT_EQ(official_class(before, after, kpe_test::column(Profile::official, "lap:left_arm")), -1);
}

// The left wrist moves 1.73 mm along x: the exact projection of the left
// wrist - left knee pair on the diagonal changes by 0.000999992 (class 0),
// the release's float32 one by at least 1e-3 (class 1).
TEST(ReleaseFloat32, PairProjectionOnTheDiagonal) {
  const Joints before = standing();
  Joints after = before;
  after[kpe::index(Joint::left_wrist)][0] = -0.208267957f;
  auto projection = [](const Joints& p) {
    const D3 d = sub(at(p, Joint::left_wrist), at(p, Joint::left_knee));
    return (d.x + d.y + d.z) / std::sqrt(3.0);
  };
  const double exact = projection(after) - projection(before);
  ASSERT_LT(std::fabs(exact), 1e-3) << exact;
  ASSERT_GT(std::fabs(exact), 1e-3 - 1e-6) << exact;
  EXPECT_EQ(official_class(before, after, kpe_test::column(Profile::official, "pdp:left_wrist:left_knee")), 1);
}

}  // namespace
