// SMPL-family parameter sequences (AMASS SMPL+H, SMPL-X stage II, Motion-X
// smplx_322) posed on the synthetic model of synthetic_body_model.h, their
// joints worked out by hand, and the errors of malformed sequences.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/import/body_model.h"
#include "engine/import/smpl_sequences.h"
#include "engine/io/npy.h"
#include "engine/kp/catalog.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/skeleton.h"
#include "tests/engine/import/synthetic_body_model.h"
#include "tests/support/engine_test_support.h"
#include "tests/support/error_message.h"
#include "tests/support/numpy_python.h"


namespace {

using namespace kpe_test::body_model;

// --- Parameter sequences ---------------------------------------------------

Array matrix(int64_t rows, int64_t cols, double fill = 0.0) {
  return {{rows, cols}, std::vector<double>(static_cast<size_t>(rows * cols), fill)};
}
Array vector_of(std::vector<double> v) { return {{static_cast<int64_t>(v.size())}, std::move(v)}; }
Array scalar(double v) { return {{}, {v}}; }

// Frame 1 of every sequence below: root Rz(90) plus translation (1, 2, 3);
// the SMPL-X ones add betas (0.5, -1).
void expect_frame(const kpe::PosedSequence& s, int64_t f, const std::vector<V3>& want, V3 trans) {
  for (size_t k = 0; k < want.size(); ++k)
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(s.joints[(f * s.num_joints + k) * 3 + a], want[k][a] + trans[a], 1e-6)
          << "frame " << f << " joint " << k << " axis " << a;
}


TEST(SmplSequences, AmassSmplh) {
  NamedArrays a;
  a["poses"] = matrix(2, 156);
  a["poses"].data[156 + 2] = kPi / 2;
  a["trans"] = vector_of({0, 0, 0, 1, 2, 3});
  a["trans"].shape = {2, 3};
  std::vector<double> betas(16, 0.0);
  a["betas"] = vector_of(betas);
  a["mocap_framerate"] = scalar(120.0);
  const auto seq = kpe::read_smpl_sequence(a, "walk_poses.npz");
  EXPECT_EQ(seq.layout, kpe::SmplSequenceLayout::amass_smplh);
  EXPECT_EQ(seq.kind, BodyModelKind::smplh);
  const BodyModel model(synthetic_model(52), kModelFile);
  const auto posed_seq = kpe::pose_smpl_sequence(model, seq);
  EXPECT_EQ(posed_seq.frames, 2);
  EXPECT_EQ(posed_seq.num_joints, 52);
  EXPECT_EQ(posed_seq.fps, 120.0);
  EXPECT_EQ(posed_seq.up, kpe::UpAxis::z);
  EXPECT_EQ(posed_seq.skeleton, "smplh");
  EXPECT_TRUE(kpe::skeleton_by_name(posed_seq.skeleton).accepts(52));
  expect_frame(posed_seq, 0, kRest, {0, 0, 0});
  expect_frame(posed_seq, 1, kRootRotated, {1, 2, 3});
  // 16 betas against 2 shape directions: said so.
  ASSERT_EQ(posed_seq.notes.size(), 1u);
  expect_mentions(posed_seq.notes[0], {"walk_poses.npz", "16 betas", "model.npz", "2 shape directions"});
}

NamedArrays stageii(int64_t frames) {
  NamedArrays a;
  a["root_orient"] = matrix(frames, 3);
  a["pose_body"] = matrix(frames, 63);
  a["pose_hand"] = matrix(frames, 90);
  a["pose_jaw"] = matrix(frames, 3);
  a["trans"] = matrix(frames, 3);
  a["betas"] = vector_of({0.5, -1.0});
  a["mocap_frame_rate"] = scalar(60.0);
  return a;
}

TEST(SmplSequences, SmplxStageii) {
  NamedArrays a = stageii(2);
  a["root_orient"].data[3 + 2] = kPi / 2;
  a["trans"].data = {0, 0, 0, 1, 2, 3};
  const auto seq = kpe::read_smpl_sequence(a, "walk_stageii.npz");
  EXPECT_EQ(seq.layout, kpe::SmplSequenceLayout::smplx_stageii);
  const auto s = kpe::pose_smpl_sequence(BodyModel(synthetic_model(55), kModelFile), seq);
  EXPECT_EQ(s.skeleton, "smplx");
  EXPECT_EQ(s.num_joints, 55);
  EXPECT_EQ(s.fps, 60.0);
  EXPECT_EQ(s.up, kpe::UpAxis::z);
  EXPECT_TRUE(s.notes.empty());
  const std::vector<V3> shaped = {{0, 0, 1.5}, {0, 0, 2.25}, {1, 0, 2}, {1, 1, 2}, {0, 1, 3}, {0, 0, 4}};
  expect_frame(s, 0, shaped, {0, 0, 0});
  // Rz(90) about the shaped J0 = (0, 0, 1.5): (x, y, z) -> (-y, x, z).
  expect_frame(s, 1, {{0, 0, 1.5}, {0, 0, 2.25}, {0, 1, 2}, {-1, 1, 2}, {-1, 0, 3}, {0, 0, 4}}, {1, 2, 3});
}

TEST(SmplSequences, SmplxStageiiJointOrder) {
  // Each part lands in its SMPL-X joint: body 1-21, jaw 22, eyes 23-24,
  // hands 25-54. Values: 1000 * part + column.
  NamedArrays a = stageii(1);
  a["pose_eye"] = matrix(1, 6);
  const std::vector<std::pair<const char*, int>> parts = {
      {"root_orient", 0}, {"pose_body", 3}, {"pose_jaw", 66}, {"pose_eye", 69}, {"pose_hand", 75}};
  for (size_t p = 0; p < parts.size(); ++p) {
    auto& d = a[parts[p].first].data;
    for (size_t c = 0; c < d.size(); ++c) d[c] = 1000.0 * (p + 1) + c;
  }
  const auto seq = kpe::read_smpl_sequence(a, "x_stageii.npz");
  ASSERT_EQ(seq.poses.size(), 165u);
  for (size_t p = 0; p < parts.size(); ++p) {
    const size_t n = a[parts[p].first].data.size();
    for (size_t c = 0; c < n; ++c) EXPECT_EQ(seq.poses[parts[p].second + c], 1000.0 * (p + 1) + c) << parts[p].first;
  }
  // Without pose_eye the eyes stay at rest.
  a.erase("pose_eye");
  const auto no_eyes = kpe::read_smpl_sequence(a, "x_stageii.npz");
  for (int c = 69; c < 75; ++c) EXPECT_EQ(no_eyes.poses[c], 0.0) << c;
}

TEST(SmplSequences, MotionXSmplx322) {
  NamedArrays a;
  a["smplx_322"] = matrix(2, 322);
  auto& d = a["smplx_322"].data;
  for (int f = 0; f < 2; ++f) {
    for (int c = 159; c < 309; ++c) d[f * 322 + c] = 0.7;  // face: moves no joint
    d[f * 322 + 312] = 0.5;
    d[f * 322 + 313] = -1.0;
  }
  d[322 + 2] = kPi / 2;
  d[322 + 309] = 1;
  d[322 + 310] = 2;
  d[322 + 311] = 3;
  for (int c = 0; c < 3; ++c) d[156 + c] = 2000 + c;  // jaw of frame 0
  for (int c = 0; c < 90; ++c) d[66 + c] = 3000 + c;  // hands of frame 0
  const auto seq = kpe::read_smpl_sequence(a, "clip.npz");
  EXPECT_EQ(seq.layout, kpe::SmplSequenceLayout::motionx_smplx322);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(seq.poses[66 + c], 2000 + c);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(seq.poses[69 + c], 0.0);
  for (int c = 0; c < 90; ++c) EXPECT_EQ(seq.poses[75 + c], 3000 + c);
  EXPECT_EQ(seq.betas.size(), 10u);
  EXPECT_TRUE(seq.notes.empty());
  const auto s = kpe::pose_smpl_sequence(BodyModel(synthetic_model(55), kModelFile), seq);
  EXPECT_EQ(s.fps, 30.0);
  EXPECT_EQ(s.up, kpe::UpAxis::y);
  EXPECT_EQ(s.skeleton, "smplx");
  expect_frame(s, 1, {{0, 0, 1.5}, {0, 0, 2.25}, {0, 1, 2}, {-1, 1, 2}, {-1, 0, 3}, {0, 0, 4}}, {1, 2, 3});
  // Betas that change over frames: frame 0's, said so.
  d[322 + 312] = 0.25;
  const auto varying = kpe::read_smpl_sequence(a, "clip.npz");
  ASSERT_EQ(varying.notes.size(), 1u);
  expect_mentions(varying.notes[0], {"clip.npz", "betas", "frame 1"});
}

TEST(SmplSequences, Errors) {
  const BodyModel smplx(synthetic_model(55), "SMPLX_NEUTRAL.npz");
  const BodyModel smplh(synthetic_model(52), "SMPLH_MALE.npz");
  {
    NamedArrays a;
    a["poses"] = matrix(2, 156);
    a["trans"] = matrix(2, 3);
    a["betas"] = vector_of({0.0});
    a["mocap_framerate"] = scalar(120.0);
    const auto seq = kpe::read_smpl_sequence(a, "walk_poses.npz");
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::pose_smpl_sequence(smplx, seq); }),
                    {"walk_poses.npz", "SMPLX_NEUTRAL.npz", "smplh", "smplx"});
    a["trans"] = matrix(3, 3);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "walk_poses.npz"); }),
                    {"walk_poses.npz", "trans", "[3, 3]", "[2, 3]"});
    a["poses"] = matrix(2, 165);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "walk_poses.npz"); }),
                    {"walk_poses.npz", "poses", "[2, 165]"});
    a["poses"] = matrix(2, 156);
    a["trans"] = matrix(2, 3);
    a.erase("mocap_framerate");
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "walk_poses.npz"); }),
                    {"walk_poses.npz", "mocap_framerate"});
    a["mocap_framerate"] = scalar(0.0);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "walk_poses.npz"); }),
                    {"walk_poses.npz", "frame rate"});
  }
  {
    const auto seq = kpe::read_smpl_sequence(stageii(2), "walk_stageii.npz");
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::pose_smpl_sequence(smplh, seq); }),
                    {"walk_stageii.npz", "SMPLH_MALE.npz", "smplx", "smplh"});
    NamedArrays a = stageii(2);
    a["pose_hand"] = matrix(2, 45);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "walk_stageii.npz"); }),
                    {"walk_stageii.npz", "pose_hand", "[2, 90]"});
    a = stageii(2);
    a.erase("pose_jaw");
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "walk_stageii.npz"); }),
                    {"walk_stageii.npz", "pose_jaw"});
  }
  {
    NamedArrays a;
    a["smplx_322"] = matrix(0, 322);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "clip.npz"); }), {"clip.npz", "smplx_322", "no frames"});
    a["smplx_322"] = matrix(4, 321);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "clip.npz"); }), {"clip.npz", "smplx_322", "322"});
  }
  {
    NamedArrays a;
    a["joints"] = matrix(2, 66);
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { kpe::read_smpl_sequence(a, "other.npz"); }), {"other.npz", "smplx_322", "poses"});
  }
}

TEST(SmplSequences, SmplhSkeleton) {
  const kpe::Skeleton& smplh = kpe::skeleton_by_name("smplh");
  const kpe::Skeleton& smpl = kpe::skeleton_by_name("smpl");
  EXPECT_TRUE(smplh.accepts(52));
  for (int j : {22, 24, 55}) EXPECT_FALSE(smplh.accepts(j)) << j;
  EXPECT_EQ(smplh.kp_index, smpl.kp_index);  // the first 22 joints are SMPL's body
  EXPECT_FALSE(smplh.has(kpe::Joint::left_eye));
  EXPECT_FALSE(smplh.has(kpe::Joint::right_eye));
  const auto available = kpe::phrase_availability(smplh, kpe::Catalog::get(kpe::Profile::paper));
  EXPECT_EQ(available, kpe::phrase_availability(smpl, kpe::Catalog::get(kpe::Profile::paper)));
}

}  // namespace
