// BVH export: the kinematic trees against the import's joint namings, the
// Euler decomposition, forward kinematics of the exported motion (kpe's BVH
// reader, bvh_fk.h) against the positions it came from when bone lengths are
// constant, the twist of a bent arm in closed form, odd input (zero-length
// bones, one frame), and the text writer against the parser.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/base/error.h"
#include "engine/export/bvh_export.h"
#include "engine/export/bvh_writer.h"
#include "engine/export/euler_zxy.h"
#include "engine/import/bvh_fk.h"
#include "engine/import/joint_map.h"
#include "engine/motion/kinematic_tree.h"
#include "engine/motion/skeleton.h"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

struct TreeCase {
  const char* skeleton;
  int joints;
};
constexpr TreeCase kTrees[] = {{"kp17", 17}, {"kp15", 15}, {"humanml3d", 22}, {"smpl", 24},
                               {"smplh", 52}, {"smplx", 25}, {"smplx", 55}};

const kpe::KinematicTree& tree_of(const TreeCase& c) {
  return kpe::kinematic_tree(kpe::skeleton_by_name(c.skeleton), c.joints);
}

Matrix3d zxy(double a, double b, double c) {
  const double d = kPi / 180;
  return (Eigen::AngleAxisd(a * d, Vector3d::UnitZ()) * Eigen::AngleAxisd(b * d, Vector3d::UnitX()) *
          Eigen::AngleAxisd(c * d, Vector3d::UnitY()))
      .toRotationMatrix();
}

// Joint positions [frames, J, 3] with every bone of a fixed length (a few to
// 40 cm) pointing in its own smoothly wandering direction: the branching
// joints' bones move independently, as a bending spine and shrugging
// shoulders do. Made without the exporter's hierarchy or solver.
std::vector<float> constant_length_motion(const kpe::KinematicTree& tree, int64_t frames, unsigned seed,
                                          std::vector<double>* lengths = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int J = tree.size();
  std::vector<double> length(J), phase(3 * J), speed(3 * J);
  for (int j = 0; j < J; ++j) length[j] = 3 + 37 * u(rng);
  for (double& p : phase) p = 2 * kPi * u(rng);
  for (double& s : speed) s = 0.05 + 0.2 * u(rng);
  if (lengths) *lengths = length;
  std::vector<float> out(static_cast<size_t>(frames) * J * 3);
  for (int64_t t = 0; t < frames; ++t) {
    std::vector<Vector3d> p(J);
    p[0] = Vector3d(10 * std::sin(0.03 * t), 90 + 5 * std::sin(0.2 * t), 3.0 * t);
    for (int j = 1; j < J; ++j) {
      Vector3d dir(tree.tpose[j][0], tree.tpose[j][1], tree.tpose[j][2]);
      for (int k = 0; k < 3; ++k) dir[k] += 0.9 * std::sin(speed[3 * j + k] * t + phase[3 * j + k]);
      p[j] = p[tree.parents[j]] + length[j] * dir.normalized();
    }
    for (int j = 0; j < J; ++j)
      for (int k = 0; k < 3; ++k) out[(t * J + j) * 3 + k] = static_cast<float>(p[j][k]);
  }
  return out;
}

// The positions of the tree's joints in forward kinematics of `motion`.
std::vector<float> joint_positions(const kpe::BvhMotion& motion, const kpe::KinematicTree& tree) {
  std::vector<int> wanted;
  for (const std::string& name : tree.names)
    for (size_t k = 0; k < motion.joints.size(); ++k)
      if (motion.joints[k].name == name && !motion.joints[k].end_site) wanted.push_back(static_cast<int>(k));
  EXPECT_EQ(wanted.size(), tree.names.size());
  return kpe::bvh_joint_positions(motion, wanted);
}

double max_difference(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) worst = std::max(worst, std::abs(double(a[i]) - b[i]));
  return worst;
}

Matrix3d local_rotation(const kpe::BvhMotion& motion, const std::string& name, int64_t frame) {
  for (const kpe::BvhJoint& j : motion.joints)
    if (j.name == name) {
      const float* v = motion.frame(frame) + j.first_column + (j.channels.size() == 6 ? 3 : 0);
      return zxy(v[0], v[1], v[2]);
    }
  ADD_FAILURE() << "no joint " << name;
  return Matrix3d::Identity();
}

TEST(KinematicTree, ParentsPrecedeChildrenAndImportReadsTheKpJointsBack) {
  for (const TreeCase& c : kTrees) {
    const kpe::KinematicTree& tree = tree_of(c);
    const kpe::Skeleton& skeleton = kpe::skeleton_by_name(c.skeleton);
    ASSERT_EQ(tree.size(), c.joints) << c.skeleton;
    EXPECT_EQ(tree.parents[0], -1);
    for (int j = 1; j < tree.size(); ++j) EXPECT_LT(tree.parents[j], j) << c.skeleton << " " << tree.names[j];
    // kpe import finds the KP joints by these names at the skeleton's own
    // KP indices (skeleton.h): the round trip maps joint to joint.
    const kpe::JointMap map = kpe::joint_map_by_name(tree.names, c.skeleton);
    const kpe::KpSelection selection = kpe::select_kp_joints(map, tree.names, c.skeleton);
    std::vector<int> expected;
    for (int k = 0; k < kpe::kNumJoints; ++k)
      if (skeleton.kp_index[k] >= 0) expected.push_back(skeleton.kp_index[k]);
    EXPECT_EQ(selection.source_index, expected) << c.skeleton;
  }
  EXPECT_THROW(kpe::kinematic_tree(kpe::skeleton_by_name("smplx"), 127), kpe::InputError);
}

TEST(EulerZxy, RecomposesAndStaysNearThePreviousFrame) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-180, 180);
  for (int i = 0; i < 1000; ++i) {
    const Matrix3d r = zxy(angle(rng), angle(rng) / 2, angle(rng));
    const kpe::EulerZxy e = kpe::euler_zxy(r);
    EXPECT_LT((zxy(e[0], e[1], e[2]) - r).norm(), 1e-9);
  }
  EXPECT_LT((zxy(30, 90, 20) - [] { auto e = kpe::euler_zxy(zxy(30, 90, 20)); return zxy(e[0], e[1], e[2]); }())
                .norm(),
            1e-9);  // gimbal lock
  // A joint turning steadily through 180 degrees keeps counting.
  kpe::EulerZxy previous{170, 0, 0};
  const kpe::EulerZxy next = kpe::euler_zxy_near(zxy(-170, 0, 0), previous);
  EXPECT_NEAR(next[0], 190, 1e-9);
  // Of the two triples of one rotation, the nearer one.
  const kpe::EulerZxy flipped = kpe::euler_zxy_near(zxy(10, 20, 30), {190, 160, 210});
  EXPECT_NEAR(flipped[0], 190, 1e-9);
  EXPECT_NEAR(flipped[1], 160, 1e-9);
  EXPECT_NEAR(flipped[2], 210, 1e-9);
}

TEST(BvhExport, ConstantBoneLengthsComeBackExactlyOnEverySkeleton) {
  for (const TreeCase& c : kTrees) {
    const kpe::KinematicTree& tree = tree_of(c);
    const int64_t frames = 120;
    const std::vector<float> joints = constant_length_motion(tree, frames, 11);
    for (kpe::RestPose rest : {kpe::RestPose::first_frame, kpe::RestPose::tpose})
      for (kpe::UpAxis up : {kpe::UpAxis::y, kpe::UpAxis::z}) {
        const kpe::BvhMotion motion = kpe::export_bvh(tree, joints.data(), frames, 30.0, rest, up);
        EXPECT_EQ(motion.frames, frames);
        // float32 angles and offsets of bones up to 40 cm: well under 0.1 mm.
        EXPECT_LT(max_difference(joint_positions(motion, tree), joints), 0.01) << c.skeleton << " " << c.joints;
      }
  }
}

TEST(BvhExport, OffsetsAreTheBoneLengthsAndTheTposeIsUpright) {
  const kpe::KinematicTree& tree = tree_of({"kp15", 15});
  std::vector<double> lengths;
  const std::vector<float> joints = constant_length_motion(tree, 10, 3, &lengths);
  const kpe::BvhMotion m = kpe::export_bvh(tree, joints.data(), 10, 30.0, kpe::RestPose::tpose, kpe::UpAxis::z);
  for (const kpe::BvhJoint& j : m.joints) {
    if (j.end_site || j.parent < 0 || j.name.find("_to_") != std::string::npos) continue;
    int index = 0;
    while (tree.names[index] != j.name) ++index;
    EXPECT_NEAR(std::hypot(j.offset[0], j.offset[1], j.offset[2]), lengths[index], 1e-4) << j.name;
    // z up: the T-pose's neck is straight up, its legs straight down.
    if (j.name == "neck") {
      EXPECT_NEAR(j.offset[2], lengths[index], 1e-4);
    }
    if (j.name == "left_knee") {
      EXPECT_NEAR(j.offset[2], -lengths[index], 1e-4);
    }
  }
}

// T-pose positions of kp15 in y-up body axes, 30 cm bones.
std::vector<Vector3d> tpose_positions(const kpe::KinematicTree& tree) {
  std::vector<Vector3d> p(tree.size(), Vector3d(0, 100, 0));
  for (int j = 1; j < tree.size(); ++j)
    p[j] = p[tree.parents[j]] + 30 * Vector3d(tree.tpose[j][0], tree.tpose[j][1], tree.tpose[j][2]);
  return p;
}

std::vector<float> flat(const std::vector<std::vector<Vector3d>>& frames) {
  std::vector<float> out;
  for (const auto& frame : frames)
    for (const Vector3d& v : frame)
      for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(v[k]));
  return out;
}

TEST(BvhExport, TheBendingPlaneOfTheElbowGivesTheUpperArmItsTwist) {
  const kpe::KinematicTree& tree = tree_of({"kp15", 15});
  const auto index = [&](const char* name) {
    return static_cast<int>(std::find(tree.names.begin(), tree.names.end(), name) - tree.names.begin());
  };
  const int shoulder = index("left_shoulder"), elbow = index("left_elbow"), wrist = index("left_wrist");
  std::vector<Vector3d> still = tpose_positions(tree), bent = still, twisted = still;
  // Frame 1: the forearm bent forward by 60 degrees. Frame 2: that bent arm
  // turned 40 degrees about the upper arm (along +x).
  const Vector3d forearm = 30 * Vector3d(std::cos(kPi / 3), 0, std::sin(kPi / 3));
  bent[wrist] = bent[elbow] + forearm;
  twisted[wrist] = twisted[elbow] + Eigen::AngleAxisd(40 * kPi / 180, Vector3d::UnitX()) * forearm;
  (void)shoulder;
  const std::vector<float> joints = flat({still, bent, twisted});
  const kpe::BvhMotion m = kpe::export_bvh(tree, joints.data(), 3, 30.0, kpe::RestPose::tpose, kpe::UpAxis::y);
  EXPECT_LT(max_difference(joint_positions(m, tree), joints), 1e-3);
  const Matrix3d elbow_bend = Eigen::AngleAxisd(60 * kPi / 180, -Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((local_rotation(m, "left_shoulder", 0) - Matrix3d::Identity()).norm(), 1e-5);
  EXPECT_LT((local_rotation(m, "left_elbow", 0) - Matrix3d::Identity()).norm(), 1e-5);
  // Bent: the elbow turns about its hinge (the rest bending normal, -y), the
  // upper arm not at all.
  EXPECT_LT((local_rotation(m, "left_shoulder", 1) - Matrix3d::Identity()).norm(), 1e-5);
  EXPECT_LT((local_rotation(m, "left_elbow", 1) - elbow_bend).norm(), 1e-5);
  // Twisted: the upper arm carries the 40 degrees about itself; the elbow
  // keeps the same bend.
  const Matrix3d twist = Eigen::AngleAxisd(40 * kPi / 180, Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((local_rotation(m, "left_shoulder", 2) - twist).norm(), 1e-5);
  EXPECT_LT((local_rotation(m, "left_elbow", 2) - elbow_bend).norm(), 1e-5);
}

TEST(BvhExport, AStraightLegHoldsItsTwistWhileTheBodyTurns) {
  // A body spinning 10 degrees a frame about the vertical whose left knee
  // bends backwards by max(0, 50 cos) degrees: straight half the time. In
  // the body's frame only the knee moves, so the thigh's rotation relative
  // to the pelvis stays the identity and the knee's is the bend about its
  // hinge axis (+x), whether or not the leg was straight just before.
  const kpe::KinematicTree& tree = tree_of({"kp15", 15});
  const auto index = [&](const char* name) {
    return static_cast<int>(std::find(tree.names.begin(), tree.names.end(), name) - tree.names.begin());
  };
  const int knee = index("left_knee"), foot = index("left_foot");
  std::vector<std::vector<Vector3d>> frames;
  std::vector<double> bends;
  for (int t = 0; t < 60; ++t) {
    std::vector<Vector3d> p = tpose_positions(tree);
    const double bend = std::max(0.0, 50 * std::cos(2 * kPi * t / 24)) * kPi / 180;
    bends.push_back(bend);
    p[foot] = p[knee] + Eigen::AngleAxisd(bend, Vector3d::UnitX()) * (p[foot] - p[knee]);
    const Eigen::AngleAxisd yaw(10.0 * t * kPi / 180, Vector3d::UnitY());
    for (Vector3d& v : p) v = yaw * v;
    frames.push_back(p);
  }
  const std::vector<float> joints = flat(frames);
  const kpe::BvhMotion m = kpe::export_bvh(tree, joints.data(), 60, 30.0, kpe::RestPose::tpose, kpe::UpAxis::y);
  EXPECT_LT(max_difference(joint_positions(m, tree), joints), 1e-3);
  for (int t = 0; t < 60; ++t) {
    EXPECT_LT((local_rotation(m, "left_hip", t) - Matrix3d::Identity()).norm(), 1e-4) << t;
    EXPECT_LT((local_rotation(m, "left_knee", t) - Eigen::AngleAxisd(bends[t], Vector3d::UnitX()).toRotationMatrix())
                  .norm(),
              1e-4)
        << t;
  }
}

TEST(BvhExport, ZeroLengthBonesAndASingleFrame) {
  const kpe::KinematicTree& tree = tree_of({"kp17", 17});
  std::vector<float> joints = constant_length_motion(tree, 5, 5);
  // The right foot on its knee, the left eye on the head, in every frame.
  for (int64_t t = 0; t < 5; ++t)
    for (int k = 0; k < 3; ++k) {
      joints[(t * 17 + 6) * 3 + k] = joints[(t * 17 + 4) * 3 + k];
      joints[(t * 17 + 15) * 3 + k] = joints[(t * 17 + 10) * 3 + k];
    }
  for (kpe::RestPose rest : {kpe::RestPose::first_frame, kpe::RestPose::tpose}) {
    const kpe::BvhMotion m = kpe::export_bvh(tree, joints.data(), 5, 30.0, rest, kpe::UpAxis::y);
    EXPECT_LT(max_difference(joint_positions(m, tree), joints), 0.01);
    for (float v : m.values) EXPECT_TRUE(std::isfinite(v));
    const kpe::BvhMotion one = kpe::export_bvh(tree, joints.data(), 1, 24.0, rest, kpe::UpAxis::y);
    EXPECT_EQ(one.frames, 1);
    EXPECT_LT(max_difference(joint_positions(one, tree), std::vector<float>(joints.begin(), joints.begin() + 51)),
              0.01);
  }
  // Every joint at one point: offsets of zero, rotations of zero, no NaN.
  const std::vector<float> point(17 * 3 * 2, 1.5f);
  const kpe::BvhMotion m = kpe::export_bvh(tree, point.data(), 2, 30.0, kpe::RestPose::first_frame, kpe::UpAxis::y);
  for (float v : m.values) EXPECT_TRUE(std::isfinite(v));
  EXPECT_LT(max_difference(joint_positions(m, tree), point), 1e-5);
}

TEST(BvhWriter, TheParserReadsBackTheSameMotion) {
  const kpe::KinematicTree& tree = tree_of({"humanml3d", 22});
  const std::vector<float> joints = constant_length_motion(tree, 7, 9);
  const kpe::BvhMotion m = kpe::export_bvh(tree, joints.data(), 7, 20.0, kpe::RestPose::first_frame, kpe::UpAxis::y);
  const std::string text = kpe::bvh_text(m);
  EXPECT_EQ(text.rfind("HIERARCHY\nROOT pelvis\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
                       "Zrotation Xrotation Yrotation\n", 0), 0u) << text.substr(0, 200);
  const kpe::BvhMotion back = kpe::parse_bvh(text, "export.bvh");
  EXPECT_EQ(back.fps, 20.0);
  EXPECT_EQ(back.frames, 7);
  ASSERT_EQ(back.joints.size(), m.joints.size());
  for (size_t j = 0; j < m.joints.size(); ++j) {
    EXPECT_EQ(back.joints[j].name, m.joints[j].end_site ? m.joints[m.joints[j].parent].name + "_End" : m.joints[j].name);
    EXPECT_EQ(back.joints[j].parent, m.joints[j].parent);
    EXPECT_EQ(back.joints[j].offset, m.joints[j].offset);
    EXPECT_EQ(back.joints[j].channels, m.joints[j].channels);
  }
  EXPECT_EQ(back.values, m.values);  // shortest round-trip float text
}

}  // namespace
