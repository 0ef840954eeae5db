#include "engine/motion/skeleton.h"

#include <algorithm>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

// SMPL-family body joints: 0 pelvis, 1 l_hip, 2 r_hip, 4 l_knee, 5 r_knee,
// 10 l_foot, 11 r_foot, 12 neck, 15 head, 16 l_shoulder, 17 r_shoulder,
// 18 l_elbow, 19 r_elbow, 20 l_wrist, 21 r_wrist; SMPL-X adds 23/24 eyes.
// SMPL+H keeps these 22 body joints and follows them with the hands.
constexpr std::array<int, kNumJoints> kSmplIndex = {0, 1, 2, 4, 5, 10, 11, 12, 16, 17,
                                                    15, 18, 19, 20, 21, -1, -1};

std::array<int, kNumJoints> smplx_index() {
  std::array<int, kNumJoints> idx = kSmplIndex;
  idx[index(Joint::left_eye)] = 23;
  idx[index(Joint::right_eye)] = 24;
  return idx;
}

std::array<int, kNumJoints> identity_index() {
  std::array<int, kNumJoints> idx{};
  for (int i = 0; i < kNumJoints; ++i) idx[i] = i;
  return idx;
}

// kp15: the KP joints in KP order without the eyes (imported skeletons that
// have no eyes, as most mocap skeletons).
std::array<int, kNumJoints> kp15_index() {
  std::array<int, kNumJoints> idx = identity_index();
  idx[index(Joint::left_eye)] = -1;
  idx[index(Joint::right_eye)] = -1;
  return idx;
}

const std::vector<Skeleton>& skeletons() {
  static const std::vector<Skeleton> all = {
      {"kp17", {kNumJoints}, identity_index()},
      {"kp15", {kNumJoints - 2}, kp15_index()},
      {"smplx", {25, 55, 127}, smplx_index()},
      {"smpl", {24}, kSmplIndex},
      {"smplh", {52}, kSmplIndex},
      {"humanml3d", {22}, kSmplIndex},
  };
  return all;
}

}  // namespace

bool Skeleton::accepts(int num_joints) const {
  return std::find(joint_counts.begin(), joint_counts.end(), num_joints) != joint_counts.end();
}

const Skeleton& skeleton_by_name(std::string_view name) {
  for (const Skeleton& s : skeletons())
    if (s.name == name) return s;
  std::string known;
  for (const std::string& n : skeleton_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown skeleton " + shown_text(name) + " (known: " + known + ")");
}

const Skeleton* skeleton_of_joint_count(int64_t num_joints) {
  for (const Skeleton& s : skeletons())
    for (int count : s.joint_counts)
      if (count == num_joints) return &s;
  return nullptr;
}

std::vector<std::string> skeleton_names() {
  std::vector<std::string> names;
  for (const Skeleton& s : skeletons()) names.push_back(s.name);
  return names;
}

}  // namespace kpe
