// Conformance to KP form: resampled lengths, linear interpolation at k/30,
// the Y-up rotation, units, the skeleton gathers and the name errors. All
// expected values are hand-computed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "engine/io/npy.h"
#include "engine/motion/conform.h"
#include "engine/base/error.h"
#include "engine/motion/skeleton.h"
#include "tests/support/engine_test_support.h"

namespace {

using kpe::Joint;
using kpe::resampled_length;
using kpe::SourceFormat;
using kpe::UpAxis;

// KP joint -> SMPL(-X) body index, written from the SMPL joint order
// (pelvis, l_hip, r_hip, spine1, l_knee, r_knee, spine2, l_ankle, r_ankle,
// spine3, l_foot, r_foot, neck, l_collar, r_collar, head, l_shoulder,
// r_shoulder, l_elbow, r_elbow, l_wrist, r_wrist, ..., SMPL-X 23/24 eyes).
const int kSmplOf[kpe::kNumJoints] = {0, 1, 2, 4, 5, 10, 11, 12, 16, 17, 15, 18, 19, 20, 21, 23, 24};

TEST(ResampledLength, ClosedCases) {
  // T = 1 is one frame at any rate.
  for (double fps : {20.0, 29.97, 30.0, 60.0, 120.0}) EXPECT_EQ(resampled_length(1, fps), 1) << fps;
  EXPECT_EQ(resampled_length(0, 30.0), 0);
  // 60 -> 30: every other frame.
  EXPECT_EQ(resampled_length(2, 60.0), 1);
  EXPECT_EQ(resampled_length(3, 60.0), 2);
  EXPECT_EQ(resampled_length(120, 60.0), 60);
  EXPECT_EQ(resampled_length(121, 60.0), 61);
  // 20 -> 30: 1.5 output frames per source frame.
  EXPECT_EQ(resampled_length(2, 20.0), 2);   // t = 0, 1/30 (1/30 < 1/20)
  EXPECT_EQ(resampled_length(3, 20.0), 4);   // the last at 0.1 s exactly
  EXPECT_EQ(resampled_length(116, 20.0), 173);
  EXPECT_EQ(resampled_length(117, 20.0), 175);
  // 120 -> 30.
  EXPECT_EQ(resampled_length(4, 120.0), 1);
  EXPECT_EQ(resampled_length(5, 120.0), 2);
  EXPECT_EQ(resampled_length(121, 120.0), 31);
  // 30 is the identity.
  for (int64_t t : {1, 2, 3, 100, 12345}) EXPECT_EQ(resampled_length(t, 30.0), t);
  // Exact multiples that float rounding could put just below an integer.
  EXPECT_EQ(resampled_length(26, 25.0), 31);     // 25 * 1.2 = 30
  EXPECT_EQ(resampled_length(5, 24.0), 6);       // 4 * 1.25 = 5
  EXPECT_EQ(resampled_length(11, 50.0), 7);      // 10 * 0.6 = 6
  // 55 frames at 110 fps span 0.5 s = 15 KP frames, and 55 at 55 fps 30;
  // 55 * (30 / 110) rounds to 14.999999999999998 in double.
  EXPECT_EQ(resampled_length(56, 110.0), 16);
  EXPECT_EQ(resampled_length(56, 55.0), 31);
  // 29.97: 999 frames span 999 / 29.97 s = 33.333... s = 1000 KP frames.
  EXPECT_EQ(resampled_length(1000, 29.97), 1001);
  EXPECT_EQ(resampled_length(100, 29.97), 100);   // 99.099...
  EXPECT_EQ(resampled_length(3000, 29.97), 3003); // 3002.002...
}

// Rows whose every coordinate is a*i + b for source frame i: linear
// interpolation at time k/30 gives a*(k*fps/30) + b.
TEST(Resample, LinearRowsAreExact) {
  for (double fps : {10.0, 20.0, 24.0, 25.0, 29.97, 50.0, 60.0, 119.88, 120.0}) {
    SCOPED_TRACE("fps " + std::to_string(fps));
    const int64_t frames = 97;
    const int width = 3;
    std::vector<float> rows(frames * width);
    for (int64_t i = 0; i < frames; ++i) {
      rows[i * width + 0] = static_cast<float>(i);
      rows[i * width + 1] = static_cast<float>(-2.0 * i + 5.0);
      rows[i * width + 2] = 7.0f;
    }
    const std::vector<float> out = kpe::resample_to_kp_fps(rows.data(), frames, width, fps);
    const int64_t n = resampled_length(frames, fps);
    ASSERT_EQ(static_cast<int64_t>(out.size()), n * width);
    for (int64_t k = 0; k < n; ++k) {
      const double t = std::min<double>(k * fps / 30.0, frames - 1);
      EXPECT_NEAR(out[k * width + 0], t, 1e-4 * (1 + t)) << k;
      EXPECT_NEAR(out[k * width + 1], -2.0 * t + 5.0, 2e-4 * (1 + t)) << k;
      EXPECT_EQ(out[k * width + 2], 7.0f) << k;
    }
  }
}

TEST(Resample, HandValues) {
  // v_i = i^2 at 20 fps: t_k = 2k/3.
  {
    const float rows[] = {0, 1, 4, 9, 16};
    const auto out = kpe::resample_to_kp_fps(rows, 5, 1, 20.0);
    const double expected[] = {0.0, 2.0 / 3.0, 2.0, 4.0, 4.0 + 2.0 / 3.0 * 5.0, 9.0 + 7.0 / 3.0, 16.0};
    ASSERT_EQ(out.size(), 7u);
    for (int k = 0; k < 7; ++k) EXPECT_NEAR(out[k], expected[k], 1e-5) << k;
  }
  // 60 fps: every other source frame exactly.
  {
    const float rows[] = {0, 1, 4, 9, 16, 25, 36};
    const auto out = kpe::resample_to_kp_fps(rows, 7, 1, 60.0);
    ASSERT_EQ(out.size(), 4u);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(out[k], static_cast<float>(4 * k * k)) << k;
  }
  // 10 fps (upsampling x3).
  {
    const float rows[] = {0, 3, 9};
    const auto out = kpe::resample_to_kp_fps(rows, 3, 1, 10.0);
    const double expected[] = {0, 1, 2, 3, 5, 7, 9};
    ASSERT_EQ(out.size(), 7u);
    for (int k = 0; k < 7; ++k) EXPECT_NEAR(out[k], expected[k], 1e-5) << k;
  }
  // 30 fps: identity.
  {
    const float rows[] = {0.5f, -1.25f, 3.0f, 8.0f};
    const auto out = kpe::resample_to_kp_fps(rows, 2, 2, 30.0);
    ASSERT_EQ(out.size(), 4u);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(out[c], rows[c]);
  }
  // A single frame stays.
  {
    const float rows[] = {1.5f, 2.5f};
    const auto out = kpe::resample_to_kp_fps(rows, 1, 2, 20.0);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0], 1.5f);
    EXPECT_EQ(out[1], 2.5f);
  }
}

std::vector<float> kp17_frame_with(int joint, float x, float y, float z) {
  std::vector<float> frame(kpe::kNumJoints * 3, 0.0f);
  frame[joint * 3 + 0] = x;
  frame[joint * 3 + 1] = y;
  frame[joint * 3 + 2] = z;
  return frame;
}

TEST(Conform, IdentityForKpForm) {
  const kpe::Skeleton& kp17 = kpe::skeleton_by_name("kp17");
  std::vector<float> src(3 * kpe::kNumJoints * 3);
  for (size_t i = 0; i < src.size(); ++i) src[i] = 0.01f * static_cast<float>(i) - 0.3f;
  const auto out = kpe::conform_sequence(kp17, src.data(), 3, kpe::kNumJoints, SourceFormat{});
  EXPECT_EQ(out, src);
}

TEST(Conform, YUpMapsHandPoint) {
  const kpe::Skeleton& kp17 = kpe::skeleton_by_name("kp17");
  const auto src = kp17_frame_with(5, 1.0f, 2.0f, 3.0f);
  const auto out = kpe::conform_sequence(kp17, src.data(), 1, kpe::kNumJoints, {30.0, UpAxis::y, 1.0});
  ASSERT_EQ(out.size(), src.size());
  EXPECT_EQ(out[15], 1.0f);
  EXPECT_EQ(out[16], -3.0f);
  EXPECT_EQ(out[17], 2.0f);
  // z up leaves it.
  const auto same = kpe::conform_sequence(kp17, src.data(), 1, kpe::kNumJoints, {30.0, UpAxis::z, 1.0});
  EXPECT_EQ(same, src);
}

TEST(Conform, YUpKeepsHandedness) {
  const kpe::Skeleton& kp17 = kpe::skeleton_by_name("kp17");
  std::vector<float> src(kpe::kNumJoints * 3, 0.0f);
  src[1 * 3 + 0] = 1;  // joint 1 = e_x
  src[2 * 3 + 1] = 1;  // joint 2 = e_y
  src[3 * 3 + 2] = 1;  // joint 3 = e_z
  const auto out = kpe::conform_sequence(kp17, src.data(), 1, kpe::kNumJoints, {30.0, UpAxis::y, 1.0});
  const float* ex = &out[3];
  const float* ey = &out[6];
  const float* ez = &out[9];
  // det[ex ey ez] = ex . (ey x ez)
  const double det = ex[0] * (ey[1] * ez[2] - ey[2] * ez[1]) - ex[1] * (ey[0] * ez[2] - ey[2] * ez[0]) +
                     ex[2] * (ey[0] * ez[1] - ey[1] * ez[0]);
  EXPECT_DOUBLE_EQ(det, 1.0);
  // The source up (+y) becomes +z.
  EXPECT_EQ(ey[0], 0.0f);
  EXPECT_EQ(ey[1], 0.0f);
  EXPECT_EQ(ey[2], 1.0f);
  // The origin stays.
  EXPECT_EQ(out[0], 0.0f);
  EXPECT_EQ(out[1], 0.0f);
  EXPECT_EQ(out[2], 0.0f);
}

TEST(Conform, Units) {
  EXPECT_DOUBLE_EQ(kpe::metres_per_unit("m"), 1.0);
  EXPECT_DOUBLE_EQ(kpe::metres_per_unit("cm"), 0.01);
  EXPECT_DOUBLE_EQ(kpe::metres_per_unit("mm"), 0.001);
  EXPECT_DOUBLE_EQ(kpe::metres_per_unit("in"), 0.0254);
  const kpe::Skeleton& kp17 = kpe::skeleton_by_name("kp17");
  const auto cm = kp17_frame_with(2, 100.0f, 250.0f, -50.0f);
  auto out = kpe::conform_sequence(kp17, cm.data(), 1, kpe::kNumJoints, {30.0, UpAxis::z, 0.01});
  EXPECT_NEAR(out[6], 1.0, 1e-6);
  EXPECT_NEAR(out[7], 2.5, 1e-6);
  EXPECT_NEAR(out[8], -0.5, 1e-6);
  const auto mm = kp17_frame_with(2, 1000.0f, -20.0f, 1.0f);
  out = kpe::conform_sequence(kp17, mm.data(), 1, kpe::kNumJoints, {30.0, UpAxis::z, 0.001});
  EXPECT_NEAR(out[6], 1.0, 1e-6);
  EXPECT_NEAR(out[7], -0.02, 1e-7);
  EXPECT_NEAR(out[8], 0.001, 1e-9);
  const auto in = kp17_frame_with(2, 1.0f, 10.0f, 100.0f);
  out = kpe::conform_sequence(kp17, in.data(), 1, kpe::kNumJoints, {30.0, UpAxis::z, 0.0254});
  EXPECT_NEAR(out[6], 0.0254, 1e-8);
  EXPECT_NEAR(out[7], 0.254, 1e-7);
  EXPECT_NEAR(out[8], 2.54, 1e-6);
}

// Centimetres, Y up and 60 fps together: frame k is source frame 2k scaled
// and rotated.
TEST(Conform, UnitsYUpAndRateTogether) {
  const kpe::Skeleton& kp17 = kpe::skeleton_by_name("kp17");
  const int64_t frames = 5;
  std::vector<float> src(frames * kpe::kNumJoints * 3, 0.0f);
  for (int64_t i = 0; i < frames; ++i) {
    src[(i * kpe::kNumJoints + 10) * 3 + 0] = 10.0f * i;    // x
    src[(i * kpe::kNumJoints + 10) * 3 + 1] = 150.0f;       // y (up)
    src[(i * kpe::kNumJoints + 10) * 3 + 2] = -20.0f * i;   // z
  }
  const auto out = kpe::conform_sequence(kp17, src.data(), frames, kpe::kNumJoints, {60.0, UpAxis::y, 0.01});
  ASSERT_EQ(out.size(), 3u * kpe::kNumJoints * 3);
  for (int k = 0; k < 3; ++k) {
    const float* head = &out[(k * kpe::kNumJoints + 10) * 3];
    EXPECT_NEAR(head[0], 0.1 * 2 * k, 1e-6) << k;
    EXPECT_NEAR(head[1], 0.2 * 2 * k, 1e-6) << k;  // -z
    EXPECT_NEAR(head[2], 1.5, 1e-6) << k;          // y
  }
}

TEST(Conform, NameErrors) {
  EXPECT_EQ(kpe::up_axis_from_id("z"), UpAxis::z);
  EXPECT_EQ(kpe::up_axis_from_id("y"), UpAxis::y);
  EXPECT_THROW(kpe::up_axis_from_id("x"), kpe::Error);
  EXPECT_THROW(kpe::up_axis_from_id(""), kpe::Error);
  EXPECT_THROW(kpe::up_axis_from_id("-y"), kpe::Error);
  EXPECT_THROW(kpe::metres_per_unit("ft"), kpe::Error);
  EXPECT_THROW(kpe::metres_per_unit("km"), kpe::Error);
  EXPECT_THROW(kpe::metres_per_unit(""), kpe::Error);
  EXPECT_THROW(kpe::skeleton_by_name("star"), kpe::Error);
  EXPECT_THROW(kpe::skeleton_by_name(""), kpe::Error);
  try {
    kpe::skeleton_by_name("mixamo");
    ADD_FAILURE() << "no throw";
  } catch (const kpe::Error& e) {
    EXPECT_NE(std::string(e.what()).find("mixamo"), std::string::npos) << e.what();
  }
  try {
    kpe::metres_per_unit("furlong");
    ADD_FAILURE() << "no throw";
  } catch (const kpe::Error& e) {
    EXPECT_NE(std::string(e.what()).find("furlong"), std::string::npos) << e.what();
  }
}

TEST(Skeleton, NamesAndJointCounts) {
  const auto names = kpe::skeleton_names();
  for (const char* n : {"kp17", "smplx", "smpl", "humanml3d"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const kpe::Skeleton& smplx = kpe::skeleton_by_name("smplx");
  EXPECT_EQ(smplx.name, "smplx");
  for (int j : {25, 55, 127}) EXPECT_TRUE(smplx.accepts(j)) << j;
  for (int j : {17, 22, 24, 52, 128}) EXPECT_FALSE(smplx.accepts(j)) << j;
  EXPECT_TRUE(kpe::skeleton_by_name("smpl").accepts(24));
  EXPECT_FALSE(kpe::skeleton_by_name("smpl").accepts(22));
  EXPECT_TRUE(kpe::skeleton_by_name("humanml3d").accepts(22));
  EXPECT_FALSE(kpe::skeleton_by_name("humanml3d").accepts(24));
  EXPECT_TRUE(kpe::skeleton_by_name("kp17").accepts(17));
  EXPECT_FALSE(kpe::skeleton_by_name("kp17").accepts(22));
}

// Source joint s of frame f holds (s, 100 + s, 1000 * f): the gathered KP
// joint j must hold its SMPL index.
void check_gather(const char* name, int num_joints, bool eyes) {
  SCOPED_TRACE(std::string(name) + " J=" + std::to_string(num_joints));
  const kpe::Skeleton& skeleton = kpe::skeleton_by_name(name);
  ASSERT_TRUE(skeleton.accepts(num_joints));
  const int64_t frames = 2;
  std::vector<float> src(frames * num_joints * 3);
  for (int64_t f = 0; f < frames; ++f)
    for (int s = 0; s < num_joints; ++s) {
      src[(f * num_joints + s) * 3 + 0] = static_cast<float>(s);
      src[(f * num_joints + s) * 3 + 1] = static_cast<float>(100 + s);
      src[(f * num_joints + s) * 3 + 2] = static_cast<float>(1000 * f);
    }
  const auto out = kpe::conform_sequence(skeleton, src.data(), frames, num_joints, kpe::SourceFormat{});
  ASSERT_EQ(out.size(), static_cast<size_t>(frames * kpe::kNumJoints * 3));
  for (int64_t f = 0; f < frames; ++f)
    for (int j = 0; j < kpe::kNumJoints; ++j) {
      const float* p = &out[(f * kpe::kNumJoints + j) * 3];
      const bool is_eye = j == kpe::index(Joint::left_eye) || j == kpe::index(Joint::right_eye);
      if (is_eye && !eyes) {
        EXPECT_FALSE(skeleton.has(static_cast<Joint>(j)));
        EXPECT_EQ(p[0], 0.0f);
        EXPECT_EQ(p[1], 0.0f);
        EXPECT_EQ(p[2], 0.0f);
        continue;
      }
      EXPECT_TRUE(skeleton.has(static_cast<Joint>(j)));
      EXPECT_EQ(p[0], static_cast<float>(kSmplOf[j])) << "KP joint " << j;
      EXPECT_EQ(p[1], static_cast<float>(100 + kSmplOf[j])) << "KP joint " << j;
      EXPECT_EQ(p[2], static_cast<float>(1000 * f)) << "KP joint " << j;
    }
}

TEST(Skeleton, GatherSmplFamily) {
  // Spot checks from the brief: feet 10/11, shoulders 16/17, eyes 23/24.
  const kpe::Skeleton& smplx = kpe::skeleton_by_name("smplx");
  EXPECT_EQ(smplx.kp_index[kpe::index(Joint::left_foot)], 10);
  EXPECT_EQ(smplx.kp_index[kpe::index(Joint::right_foot)], 11);
  EXPECT_EQ(smplx.kp_index[kpe::index(Joint::left_shoulder)], 16);
  EXPECT_EQ(smplx.kp_index[kpe::index(Joint::right_shoulder)], 17);
  EXPECT_EQ(smplx.kp_index[kpe::index(Joint::left_eye)], 23);
  EXPECT_EQ(smplx.kp_index[kpe::index(Joint::right_eye)], 24);
  for (const char* n : {"smpl", "humanml3d"}) {
    EXPECT_EQ(kpe::skeleton_by_name(n).kp_index[kpe::index(Joint::left_eye)], -1) << n;
    EXPECT_EQ(kpe::skeleton_by_name(n).kp_index[kpe::index(Joint::right_eye)], -1) << n;
  }
  check_gather("smplx", 25, true);
  check_gather("smplx", 55, true);
  check_gather("smplx", 127, true);
  check_gather("smpl", 24, false);
  check_gather("humanml3d", 22, false);
}

TEST(Skeleton, GatherKp17IsIdentity) {
  const kpe::Skeleton& kp17 = kpe::skeleton_by_name("kp17");
  std::vector<float> src(2 * kpe::kNumJoints * 3);
  for (size_t i = 0; i < src.size(); ++i) src[i] = static_cast<float>(i);
  EXPECT_EQ(kpe::conform_sequence(kp17, src.data(), 2, kpe::kNumJoints, kpe::SourceFormat{}), src);
  for (int j = 0; j < kpe::kNumJoints; ++j) EXPECT_TRUE(kp17.has(static_cast<Joint>(j)));
}

// A joint count the skeleton does not accept is bad input: the gather would
// read outside each frame (smplx reads index 24 of a 17-joint row). The
// buffer here is large enough that a missing check reads valid memory.
TEST(Conform, RejectsJointCountTheSkeletonDoesNotAccept) {
  std::vector<float> src(4 * 127 * 3, 0.5f);
  EXPECT_THROW(kpe::conform_sequence(kpe::skeleton_by_name("smplx"), src.data(), 2, 17, SourceFormat{}),
               kpe::Error);
  EXPECT_THROW(kpe::conform_sequence(kpe::skeleton_by_name("humanml3d"), src.data(), 2, 24, SourceFormat{}),
               kpe::Error);
}

// A real HumanML3D clip (20 fps, Y up, metres): the conformed frame 3m is
// source frame 2m, and frames 3m+1, 3m+2 interpolate at 2m + 2/3, 2m + 4/3.
TEST(Conform, RealHumanml3dClip) {
  const auto samples = kpe_test::humanml3d_samples();
  if (samples.empty()) GTEST_SKIP() << "no humanml3d samples under " << kpe_test::shared_dir();
  for (const auto& path : samples) {
    SCOPED_TRACE(path.string());
    const auto npy = kpe::read_npy_file<float>(path.string());
    ASSERT_EQ(npy.shape.size(), 3u);
    ASSERT_EQ(npy.shape[1], 22);
    ASSERT_EQ(npy.shape[2], 3);
    const int64_t T = npy.shape[0];
    const auto out = kpe::conform_sequence(kpe::skeleton_by_name("humanml3d"), npy.data.data(), T, 22,
                                           {20.0, UpAxis::y, 1.0});
    const int64_t n = resampled_length(T, 20.0);
    ASSERT_EQ(static_cast<int64_t>(out.size()), n * kpe::kNumJoints * 3);
    // Source joint s of frame i, rotated to z up.
    auto src = [&](int64_t i, int s, int axis) -> double {
      const float* p = &npy.data[(i * 22 + s) * 3];
      return axis == 0 ? p[0] : axis == 1 ? -p[2] : p[1];
    };
    for (int64_t k = 0; k < n; ++k) {
      const int64_t i = (2 * k) / 3;
      const double w = (2.0 * k) / 3.0 - static_cast<double>(i);
      for (int j = 0; j < 15; ++j)  // the 15 non-eye joints
        for (int a = 0; a < 3; ++a) {
          const double expected = w == 0.0 ? src(i, kSmplOf[j], a)
                                           : (1 - w) * src(i, kSmplOf[j], a) + w * src(i + 1, kSmplOf[j], a);
          ASSERT_NEAR(out[(k * kpe::kNumJoints + j) * 3 + a], expected, 2e-6)
              << "frame " << k << " joint " << j << " axis " << a;
        }
      for (int j = 15; j < 17; ++j)
        for (int a = 0; a < 3; ++a) EXPECT_EQ(out[(k * kpe::kNumJoints + j) * 3 + a], 0.0f);
    }
  }
}

// A piece of a sequence, conformed from only the source frames
// resample_source_span names, is bit for bit the same frames of the whole
// sequence: long sequences are conformed batch by batch.
TEST(Conform, PiecesAreTheFramesOfTheWhole) {
  const kpe::Skeleton& smpl = kpe::skeleton_by_name("smpl");
  const int joints = 24;
  const int64_t frames = 211;
  std::vector<float> src(frames * joints * 3);
  for (size_t i = 0; i < src.size(); ++i) src[i] = static_cast<float>(std::sin(0.37 * static_cast<double>(i)));
  for (double fps : {1.0, 7.5, 20.0, 29.97, 30.0, 60.0, 119.88, 120.0}) {
    SCOPED_TRACE("fps " + std::to_string(fps));
    const SourceFormat format{fps, UpAxis::y, 0.01};
    const std::vector<float> whole = kpe::conform_sequence(smpl, src.data(), frames, joints, format);
    const int64_t length = resampled_length(frames, fps);
    for (int64_t piece : {1, 2, 7, 64}) {
      for (int64_t k0 = 0; k0 < length; k0 += piece) {
        const int64_t k1 = std::min(length, k0 + piece);
        const kpe::SourceSpan span = kpe::resample_source_span(frames, fps, k0, k1);
        ASSERT_LE(0, span.first);
        ASSERT_LE(span.end, frames);
        // Only the span is given, in a buffer of its own.
        std::vector<float> source(src.begin() + span.first * joints * 3, src.begin() + span.end * joints * 3);
        std::vector<float> out((k1 - k0) * kpe::kNumJoints * 3, std::nanf(""));
        kpe::conform_frames_into(smpl, source.data(), frames, joints, format, k0, k1, out.data());
        ASSERT_EQ(0, std::memcmp(out.data(), whole.data() + k0 * kpe::kNumJoints * 3, out.size() * sizeof(float)))
            << "frames " << k0 << ".." << k1 - 1;
      }
    }
  }
}

}  // namespace

// The rule `kpe import` and kpe.extract share for arrays named no skeleton.
TEST(Conform, SkeletonOfJointCount) {
  const std::vector<std::pair<int, std::string>> expected = {
      {15, "kp15"}, {17, "kp17"}, {22, "humanml3d"}, {24, "smpl"}, {52, "smplh"},
      {25, "smplx"}, {55, "smplx"}, {127, "smplx"}};
  for (const auto& [joints, name] : expected) {
    const kpe::Skeleton* s = kpe::skeleton_of_joint_count(joints);
    ASSERT_NE(s, nullptr) << joints;
    EXPECT_EQ(s->name, name) << joints;
  }
  for (int joints : {0, 1, 16, 23, 53, 128}) EXPECT_EQ(kpe::skeleton_of_joint_count(joints), nullptr) << joints;
  // Each count names one skeleton, so the rule does not depend on the table's order.
  std::map<int, std::string> owner;
  for (const std::string& name : kpe::skeleton_names())
    for (int count : kpe::skeleton_by_name(name).joint_counts)
      EXPECT_TRUE(owner.emplace(count, name).second) << count << ": " << owner[count] << " and " << name;
}
