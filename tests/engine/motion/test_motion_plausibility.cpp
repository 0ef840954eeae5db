// The plausibility checks of imported motion on constructed bodies: the
// procedural walker (a 1.65 m body, upright, at walking speeds) passes; the
// same walker read with the wrong up axis, in the wrong unit or moving too
// fast fails with the option that would fix it. The real recordings are
// checked where they are read (test_import_run).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "engine/motion/motion_plausibility.h"
#include "engine/motion/synthetic_motion.h"

namespace {

using kpe::SourceFormat;
using kpe::UpAxis;

const kpe::Skeleton& kp17() { return kpe::skeleton_by_name("kp17"); }

constexpr int64_t kFrames = 90;

std::vector<float> walker() { return kpe::synthetic_walk(kFrames, 7); }

kpe::BodyMeasures measures_of(const std::vector<float>& joints, double fps = 30.0) {
  return kpe::measure_body(kp17(), joints.data(), static_cast<int64_t>(joints.size() / 51), 17, fps);
}

// The problem of `joints` stored as kpe stores them, read from a source as `read_as`.
std::string problem_of(const std::vector<float>& joints, const SourceFormat& read_as) {
  return kpe::implausibility(measures_of(joints, read_as.fps), read_as).value_or("");
}

// (x, y, z) -> (x, -z, y): what a z-up source read as y up is stored as.
std::vector<float> read_z_up_as_y_up(std::vector<float> joints) {
  for (size_t i = 0; i < joints.size(); i += 3) {
    const float y = joints[i + 1], z = joints[i + 2];
    joints[i + 1] = -z;
    joints[i + 2] = y;
  }
  return joints;
}

std::vector<float> scaled(std::vector<float> joints, float factor) {
  for (float& v : joints) v *= factor;
  return joints;
}

TEST(MotionPlausibility, TheWalkerIsABody) {
  const kpe::BodyMeasures m = measures_of(walker());
  EXPECT_EQ(m.frames, kFrames);
  EXPECT_DOUBLE_EQ(m.upright_share(), 1.0);
  // Head 0.14 + neck-pelvis 0.52 + hip 0.11 + thigh 0.45 + shank and foot about 0.43.
  EXPECT_NEAR(m.standing_height, 1.65, 0.05);
  // Its pose jumps where an idle stretch starts or ends (10 m/s on a step).
  EXPECT_LT(m.top_speed, kpe::kMaxJointSpeed);
  EXPECT_EQ(m.fast_seconds, 0.0);
  EXPECT_EQ(kpe::implausibility(m, SourceFormat{}), std::nullopt);
}

TEST(MotionPlausibility, AZUpSourceReadAsYUpNamesUpAxisZ) {
  const std::vector<float> lying = read_z_up_as_y_up(walker());
  const kpe::BodyMeasures m = measures_of(lying);
  EXPECT_DOUBLE_EQ(m.upright_share(), 0.0);
  EXPECT_DOUBLE_EQ(m.trunk_along[3], 1.0);  // -y
  EXPECT_EQ(problem_of(lying, {20.0, UpAxis::y, 1.0}),
            "head above the pelvis in 0% of frames, along the source's z axis in 100%: z up? try --up-axis z");
}

TEST(MotionPlausibility, AYUpSourceReadAsZUpNamesUpAxisY) {
  // Stored as read: the y-up source's trunk lies along +y.
  std::vector<float> source = walker();
  for (size_t i = 0; i < source.size(); i += 3) {
    const float y = source[i + 1], z = source[i + 2];
    source[i + 1] = z;
    source[i + 2] = -y;
  }
  EXPECT_EQ(problem_of(source, {30.0, UpAxis::z, 1.0}),
            "head above the pelvis in 0% of frames, along the source's y axis in 100%: y up? try --up-axis y");
}

TEST(MotionPlausibility, UpsideDownAndLyingAlongXNameNoAxis) {
  std::vector<float> upside_down = walker();
  for (size_t i = 0; i < upside_down.size(); i += 3) upside_down[i + 2] = -upside_down[i + 2];
  EXPECT_EQ(problem_of(upside_down, {30.0, UpAxis::z, 1.0}),
            "head above the pelvis in 0% of frames, below it in 100%: upside down (--no-sanity imports it as it is)");
  std::vector<float> along_x = walker();
  for (size_t i = 0; i < along_x.size(); i += 3) std::swap(along_x[i], along_x[i + 2]);
  EXPECT_EQ(problem_of(along_x, {30.0, UpAxis::z, 1.0}),
            "head above the pelvis in 0% of frames: not a standing body along any axis (--no-sanity imports it as "
            "it is)");
}

TEST(MotionPlausibility, AHeightOffByAUnitNamesTheUnit) {
  const kpe::BodyMeasures cm = measures_of(scaled(walker(), 100.0f));
  EXPECT_NEAR(cm.standing_height, 165.0, 5.0);
  EXPECT_EQ(kpe::implausibility(cm, SourceFormat{}).value_or(""),
            "standing height " + std::to_string(static_cast<int>(std::lround(cm.standing_height))) +
                " m (a body is 0.5 to 2.5 m): centimetres? try --units cm");
  for (auto [factor, read_units, fix] : {std::tuple{100.0f, 1.0, "centimetres? try --units cm"},
                                         std::tuple{1000.0f, 1.0, "millimetres? try --units mm"},
                                         std::tuple{1.0f / 0.0254f, 1.0, "inches? try --units in"},
                                         std::tuple{1.0f / 0.056444f, 1.0, "CMU units? try --scale 0.056444"},
                                         std::tuple{0.01f, 0.01, "metres? try --units m"}}) {
    const std::string problem = problem_of(scaled(walker(), factor), {30.0, UpAxis::z, read_units});
    EXPECT_NE(problem.find("(a body is 0.5 to 2.5 m): " + std::string(fix)), std::string::npos) << problem;
  }
  // A point is no body at any scale.
  const std::vector<float> point(kFrames * 51, 0.0f);
  EXPECT_EQ(problem_of(point, SourceFormat{}),
            "standing height 0 m (a body is 0.5 to 2.5 m): no unit makes it a body (--no-sanity imports it as it "
            "is)");
}

TEST(MotionPlausibility, JointsFasterThanABodyForMoreThanAFewFramesAreRefused) {
  // The walker's right wrist moved 1 m out on every other frame from frame
  // 30: the steps into and out of each such frame are 30 m/s.
  const int wrist = kpe::index(kpe::Joint::right_wrist);
  const auto with_moved_frames = [&](int moved) {
    std::vector<float> joints = walker();
    for (int k = 0; k < moved; ++k) joints[((30 + 2 * k) * 17 + wrist) * 3] += 1.0f;
    return joints;
  };
  // One moved frame (a capture glitch): two fast steps, 0.067 s, allowed.
  const kpe::BodyMeasures glitch = measures_of(with_moved_frames(1));
  EXPECT_GT(glitch.top_speed, 25.0);
  EXPECT_NEAR(glitch.fast_seconds, 2.0 / 30.0, 1e-9);
  EXPECT_EQ(kpe::implausibility(glitch, SourceFormat{}), std::nullopt);
  // Two (0.13 s) and fifteen (1 s) are not a body's.
  for (int moved : {2, 15}) {
    const kpe::BodyMeasures m = measures_of(with_moved_frames(moved));
    EXPECT_NEAR(m.fast_seconds, 2.0 * moved / 30.0, 1e-9);
    const std::string problem = kpe::implausibility(m, SourceFormat{}).value_or("");
    EXPECT_EQ(problem.substr(0, 30), "joints faster than 20 m/s for ") << problem;
    EXPECT_NE(problem.find("not one body's motion, or not 30 fps? --fps sets the rate"), std::string::npos)
        << problem;
  }
}

TEST(MotionPlausibility, SpeedsAreMeasuredOverAThirtiethOfASecondAtHighRates) {
  // The walker at 120 fps (each frame four times): steps of four frames
  // give its own speeds, not zero and not four times them.
  const std::vector<float> walk = walker();
  std::vector<float> slow;
  for (int64_t f = 0; f < kFrames; ++f)
    for (int k = 0; k < 4; ++k) slow.insert(slow.end(), walk.begin() + f * 51, walk.begin() + (f + 1) * 51);
  EXPECT_NEAR(measures_of(slow, 120.0).top_speed, measures_of(walk).top_speed, 1e-4);
  // The same 30 fps walk read as 300 fps is ten times faster than a body.
  EXPECT_NE(problem_of(walker(), {300.0, UpAxis::z, 1.0}).find("not 300 fps? --fps sets the rate"),
            std::string::npos);
}

}  // namespace
