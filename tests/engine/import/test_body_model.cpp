// SMPL-family body models on the synthetic model of synthetic_body_model.h
// (parameter sequences: test_smpl_sequences.cpp). Expected joints are worked
// out by hand from the rotations about the coordinate axes.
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

void expect_joints(const std::vector<double>& got, const std::vector<V3>& want, double tol = 1e-12) {
  for (size_t k = 0; k < want.size(); ++k)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(got[k * 3 + a], want[k][a], tol) << "joint " << k << " axis " << a;
}

std::vector<double> posed(const BodyModel& m, const std::vector<double>& pose, V3 trans = {0, 0, 0},
                          const std::vector<double>& betas = {}) {
  const std::vector<double> rest = m.rest_joints(betas);
  std::vector<double> out(m.num_joints() * 3);
  m.pose_frame(rest.data(), pose.data(), trans.data(), out.data());
  return out;
}

std::vector<double> zero_pose(const BodyModel& m) { return std::vector<double>(m.num_joints() * 3, 0.0); }

void set_joint(std::vector<double>& pose, int joint, V3 w, int stride = 0) {
  for (int a = 0; a < 3; ++a) pose[stride + joint * 3 + a] = w[a];
}


// --- Rodrigues -----------------------------------------------------------

void expect_matrix(const std::array<double, 9>& got, const std::array<double, 9>& want, double tol) {
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(got[i], want[i], tol) << "entry " << i;
}

TEST(Rodrigues, AxisRotations) {
  // Every quadrant of the reduction by pi/2, its boundaries, and angles past
  // the reduction's range (std::sin and std::cos there).
  for (double t : {0.3, kPi / 4, kPi / 2, 2.0, 3 * kPi / 4, kPi, 4.0, 5.5, 2 * kPi, 7.0, 100.0, 9e4, 2e5, 1e7}) {
    SCOPED_TRACE(t);
    const double c = std::cos(t), s = std::sin(t);
    const double wx[3] = {t, 0, 0}, wy[3] = {0, t, 0}, wz[3] = {0, 0, t};
    expect_matrix(kpe::rodrigues(wx), {1, 0, 0, 0, c, -s, 0, s, c}, 2e-15);
    expect_matrix(kpe::rodrigues(wy), {c, 0, s, 0, 1, 0, -s, 0, c}, 2e-15);
    expect_matrix(kpe::rodrigues(wz), {c, -s, 0, s, c, 0, 0, 0, 1}, 2e-15);
    // The negative angle is the transpose.
    const double nz[3] = {0, 0, -t};
    expect_matrix(kpe::rodrigues(nz), {c, s, 0, -s, c, 0, 0, 0, 1}, 2e-15);
  }
}

TEST(Rodrigues, DiagonalAxisPermutesAxes) {
  // 120 degrees about (1, 1, 1) / sqrt(3) takes x -> y -> z -> x.
  const double t = 2 * kPi / 3 / std::sqrt(3.0);
  const double w[3] = {t, t, t};
  expect_matrix(kpe::rodrigues(w), {0, 0, 1, 1, 0, 0, 0, 1, 0}, 1e-15);
}

TEST(Rodrigues, SmallAngleLimit) {
  // Below 1e-8: exactly I + [w]x.
  const double w[3] = {1e-9, -2e-9, 3e-9};
  const auto R = kpe::rodrigues(w);
  const std::array<double, 9> first_order = {1, -3e-9, -2e-9, 3e-9, 1, -1e-9, 2e-9, 1e-9, 1};
  for (int i = 0; i < 9; ++i) EXPECT_EQ(R[i], first_order[i]) << i;
  const double zero[3] = {0, 0, 0};
  expect_matrix(kpe::rodrigues(zero), {1, 0, 0, 0, 1, 0, 0, 0, 1}, 0.0);
  // Just above the cut the closed form agrees with the first-order term to
  // second order (t^2 / 2 = 5e-15).
  const double v[3] = {6e-8, 0, 8e-8};  // t = 1e-7
  const auto S = kpe::rodrigues(v);
  expect_matrix(S, {1, -8e-8, 0, 8e-8, 1, -6e-8, 0, 6e-8, 1}, 1e-14);
}

// --- Body model ----------------------------------------------------------

TEST(BodyModel, KindFromJoints) {
  EXPECT_EQ(BodyModel(synthetic_model(24), kModelFile).kind(), BodyModelKind::smpl);
  EXPECT_EQ(BodyModel(synthetic_model(52), kModelFile).kind(), BodyModelKind::smplh);
  EXPECT_EQ(BodyModel(synthetic_model(55), kModelFile).kind(), BodyModelKind::smplx);
  const BodyModel m(synthetic_model(24, 4294967295.0), kModelFile);  // uint32 root marker
  EXPECT_EQ(m.num_joints(), 24);
  EXPECT_EQ(m.num_shape_directions(), kDirections);
  const std::vector<int> parents(m.parents().begin(), m.parents().begin() + 7);
  EXPECT_EQ(parents, (std::vector<int>{-1, 0, 1, 2, 3, 4, 4}));
}

TEST(BodyModel, RestPose) {
  for (int joints : {24, 52, 55}) {
    const BodyModel m(synthetic_model(joints), kModelFile);
    const auto got = posed(m, zero_pose(m));
    expect_joints(got, kRest);
    for (int k = 5; k < joints; ++k) expect_joints({got.begin() + k * 3, got.begin() + k * 3 + 3}, {kRest[5]});
  }
}

TEST(BodyModel, BetasMoveRestJoints) {
  const BodyModel m(synthetic_model(24), kModelFile);
  // betas (0.5, -1): J0 +0.5 z, J1 +0.25 z, J4 -1 x, joints 5.. -2 x.
  const std::vector<V3> want = {{0, 0, 1.5}, {0, 0, 2.25}, {1, 0, 2}, {1, 1, 2}, {0, 1, 3}, {0, 0, 4}};
  expect_joints(m.rest_joints(std::vector<double>{0.5, -1.0}), want);
  // Longer betas are truncated to the model's two directions.
  expect_joints(m.rest_joints(std::vector<double>{0.5, -1.0, 7.0, 9.0}), want);
  // Shorter ones are zero-padded: only direction 0 acts.
  expect_joints(m.rest_joints(std::vector<double>{0.5}),
                {{0, 0, 1.5}, {0, 0, 2.25}, {1, 0, 2}, {1, 1, 2}, {1, 1, 3}, {2, 0, 4}});
  // And posing starts from the shaped joints.
  expect_joints(posed(m, zero_pose(m), {0, 0, 0}, {0.5, -1.0}), want);
}

TEST(BodyModel, RootRotation) {
  const BodyModel m(synthetic_model(24), kModelFile);
  auto pose = zero_pose(m);
  set_joint(pose, 0, {0, 0, kPi / 2});  // Rz(90): (x, y, z) -> (-y, x, z) about J0
  expect_joints(posed(m, pose), kRootRotated);
}

TEST(BodyModel, ChildRotationWithTranslation) {
  const BodyModel m(synthetic_model(24), kModelFile);
  auto pose = zero_pose(m);
  set_joint(pose, 2, {kPi / 2, 0, 0});  // Rx(90): (x, y, z) -> (x, -z, y) about J2
  expect_joints(posed(m, pose, {10, 20, 30}),
                {{10, 20, 31}, {10, 20, 32}, {11, 20, 32}, {11, 20, 33}, {11, 19, 33}, {12, 18, 32}});
}

TEST(BodyModel, RotationsCompose) {
  const BodyModel m(synthetic_model(24), kModelFile);
  auto pose = zero_pose(m);
  set_joint(pose, 0, {0, 0, kPi / 2});
  set_joint(pose, 2, {kPi / 2, 0, 0});
  // G2 = Rz Rx: J3 = J2' + Rz Rx (0, 1, 0) = (0, 1, 2) + Rz (0, 0, 1).
  // J4 = (0, 1, 2) + Rz Rx (0, 1, 1) = (0, 1, 2) + Rz (0, -1, 1) = (1, 1, 3).
  // Joint 5 = (0, 1, 2) + Rz Rx (1, 0, 2) = (0, 1, 2) + Rz (1, -2, 0).
  expect_joints(posed(m, pose), {{0, 0, 1}, {0, 0, 2}, {0, 1, 2}, {0, 1, 3}, {1, 1, 3}, {2, 2, 2}});
  // Joint 4 rotated too: joint 5 = J4' + Rz Rx Rz (1, -1, 1).
  set_joint(pose, 4, {0, 0, kPi / 2});
  // Rz (1, -1, 1) = (1, 1, 1); Rx -> (1, -1, 1); Rz -> (1, 1, 1).
  expect_joints(posed(m, pose), {{0, 0, 1}, {0, 0, 2}, {0, 1, 2}, {0, 1, 3}, {1, 1, 3}, {2, 2, 4}});
  // A leaf's rotation moves nothing.
  auto leaf = zero_pose(m);
  set_joint(leaf, 23, {0.4, -1.1, 2.0});
  expect_joints(posed(m, leaf), kRest);
}

TEST(BodyModel, PoseFramesAsFloat32) {
  const BodyModel m(synthetic_model(24), kModelFile);
  std::vector<double> poses(2 * 72, 0.0);
  set_joint(poses, 0, {0, 0, kPi / 2}, 72);  // frame 1: the root rotation
  const std::vector<double> trans = {0, 0, 0, 1, 2, 3};
  const auto rest = m.rest_joints({});
  const auto joints = m.pose_frames(rest, poses, trans, 2, 72);
  ASSERT_EQ(joints.size(), 2u * 24 * 3);
  EXPECT_EQ(joints[4 * 3 + 0], 1.0f);                   // frame 0 joint 4 at rest
  EXPECT_NEAR(joints[(24 + 4) * 3 + 0], -1.0 + 1, 1e-6);  // frame 1 joint 4 (-1, 1, 3) + trans
  EXPECT_NEAR(joints[(24 + 4) * 3 + 1], 1.0 + 2, 1e-6);
  EXPECT_NEAR(joints[(24 + 4) * 3 + 2], 3.0 + 3, 1e-6);
  const std::string e = kpe_test::message_of<kpe::InputError>([&] { m.pose_frames(rest, poses, trans, 2, 69); });
  expect_mentions(e, {"model.npz", "69", "24 joints"});
}

TEST(BodyModel, FramesInLanesAndTheRemainder) {
  // 11 frames: one full block of eight and a remainder of three. Frames 3
  // and 9 hold the root rotation, frame 6 the child rotation; each frame has
  // its own translation.
  const BodyModel m(synthetic_model(24), kModelFile);
  const int64_t T = 11;
  std::vector<double> poses(T * 72, 0.0), trans(T * 3);
  for (int64_t f = 0; f < T; ++f) trans[f * 3 + 0] = 0.5 * f, trans[f * 3 + 1] = -f, trans[f * 3 + 2] = 2.0 * f;
  set_joint(poses, 0, {0, 0, kPi / 2}, 3 * 72);
  set_joint(poses, 0, {0, 0, kPi / 2}, 9 * 72);
  set_joint(poses, 2, {kPi / 2, 0, 0}, 6 * 72);
  const auto joints = m.pose_frames(m.rest_joints({}), poses, trans, T, 72);
  const std::vector<V3> child = {{0, 0, 1}, {0, 0, 2}, {1, 0, 2}, {1, 0, 3}, {1, -1, 3}, {2, -2, 2}};
  for (int64_t f = 0; f < T; ++f) {
    const std::vector<V3>& want = (f == 3 || f == 9) ? kRootRotated : f == 6 ? child : kRest;
    for (size_t k = 0; k < want.size(); ++k)
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(joints[(f * 24 + k) * 3 + a], want[k][a] + trans[f * 3 + a], 1e-5)
            << "frame " << f << " joint " << k << " axis " << a;
  }
}

// The SMPL-X tree (the smplx package's parents) with random rest joints and
// poses (angles up to 2.6 rad, one frame near zero), against forward
// kinematics NumPy computes with 4x4 transforms chained as smplx's
// batch_rigid_transform does. Arrays pass as float32 .npy files; NumPy
// works in float64 from the same float32 values.
constexpr const char* kNumpyKinematics = R"(
import numpy as np, sys
d = sys.argv[1]
parents = [-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 15, 15, 15,
           20, 25, 26, 20, 28, 29, 20, 31, 32, 20, 34, 35, 20, 37, 38,
           21, 40, 41, 21, 43, 44, 21, 46, 47, 21, 49, 50, 21, 52, 53]
J, T = 55, 13
rng = np.random.default_rng(5)
rest = rng.uniform(-0.3, 0.3, (J, 3)).astype(np.float32)
poses = rng.uniform(-1.5, 1.5, (T, J, 3)).astype(np.float32)
poses[4] *= np.float32(1e-9)
trans = rng.uniform(-2, 2, (T, 3)).astype(np.float32)
def rodrigues(w):
    t = np.linalg.norm(w)
    k = w / t if t >= 1e-8 else w
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    if t < 1e-8:
        return np.eye(3) + K
    return np.eye(3) + np.sin(t) * K + (1 - np.cos(t)) * K @ K
R64, P64, T64 = rest.astype(np.float64), poses.astype(np.float64), trans.astype(np.float64)
joints = np.zeros((T, J, 3))
for f in range(T):
    G = []
    for k in range(J):
        M = np.eye(4)
        M[:3, :3] = rodrigues(P64[f, k])
        M[:3, 3] = R64[k] - (R64[parents[k]] if k else 0)
        G.append(M if k == 0 else G[parents[k]] @ M)
        joints[f, k] = G[k][:3, 3] + T64[f]
np.save(d + '/parents.npy', np.array(parents, dtype=np.float32))
np.save(d + '/rest.npy', rest)
np.save(d + '/poses.npy', poses.reshape(T, J * 3))
np.save(d + '/trans.npy', trans)
np.save(d + '/joints.npy', joints.astype(np.float32))
)";

TEST(BodyModel, MatchesNumpyKinematicsOnTheSmplxTree) {
  if (!kpe_test::has_numpy_python()) GTEST_SKIP() << "no /usr/bin/python3 with NumPy";
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("kpe_fk_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  kpe_test::run_numpy_script(dir, kNumpyKinematics, dir.string());
  auto load = [&](const char* name) {
    const kpe::NpyArray<double> a = kpe::read_npy_file<double>((dir / name).string());
    return Array{a.shape, a.data};
  };
  const Array parents = load("parents.npy"), rest = load("rest.npy"), poses = load("poses.npy"),
              trans = load("trans.npy"), want = load("joints.npy");
  std::filesystem::remove_all(dir);
  ASSERT_EQ(want.shape, (std::vector<int64_t>{13, 55, 3}));
  // The model: one vertex per joint at its rest position, regressed by the
  // identity; no shape directions act.
  const int J = 55;
  NamedArrays a;
  a["v_template"] = rest;
  a["shapedirs"] = {{J, 3, 1}, std::vector<double>(J * 3, 0.0)};
  a["J_regressor"] = {{J, J}, std::vector<double>(J * J, 0.0)};
  for (int k = 0; k < J; ++k) a["J_regressor"].data[k * J + k] = 1.0;
  a["kintree_table"] = {{2, J}, parents.data};
  for (int k = 0; k < J; ++k) a["kintree_table"].data.push_back(k);
  const BodyModel m(a, kModelFile);
  EXPECT_EQ(m.kind(), BodyModelKind::smplx);
  const auto got = m.pose_frames(m.rest_joints({}), poses.data, trans.data, 13, J * 3);
  ASSERT_EQ(got.size(), want.data.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want.data[i], 2e-6) << "value " << i;
}

TEST(BodyModel, ModelErrors) {
  {
    auto a = synthetic_model(24);
    a["J_regressor"].shape = {24, kVertices - 1};
    a["J_regressor"].data.resize(24 * (kVertices - 1));
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(a, kModelFile); }), {"model.npz", "J_regressor", "5 columns", "6 vertices"});
  }
  expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(synthetic_model(5), kModelFile); }), {"model.npz", "J_regressor", "5 joints"});
  {
    auto a = synthetic_model(24);
    a.erase("shapedirs");
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(a, kModelFile); }), {"model.npz", "shapedirs"});
  }
  {
    auto a = synthetic_model(24);
    a["shapedirs"].shape = {kVertices, kDirections, 3};
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(a, kModelFile); }), {"model.npz", "shapedirs", "[6, 2, 3]"});
  }
  {
    auto a = synthetic_model(24);
    a["v_template"].data.pop_back();
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(a, kModelFile); }), {"model.npz", "v_template", "17 values"});
  }
  {
    auto a = synthetic_model(24);
    a["kintree_table"].data[3] = 5;  // joint 3 under joint 5
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(a, kModelFile); }), {"model.npz", "kintree_table", "joint 3"});
  }
  {
    auto a = synthetic_model(24);
    a["kintree_table"].data[0] = 0;
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(a, kModelFile); }), {"model.npz", "kintree_table", "joint 0"});
  }
  {
    auto a = synthetic_model(24);
    a["kintree_table"] = synthetic_model(23)["kintree_table"];
    expect_mentions(kpe_test::message_of<kpe::InputError>([&] { BodyModel(a, kModelFile); }), {"model.npz", "kintree_table", "[2, 24]"});
  }
}

}  // namespace
