// A hand-built standing pose in KP form, for tests whose motions are known
// by hand: metres, z up; right hip at +x, so forward is +y. Head 1.7 m, neck
// 1.5, pelvis 1.0, hips 0.1 m aside and 5 cm below it, knees 0.5, feet 0.1:
// its bone chain head-neck-pelvis-hip-knee-foot is
// 0.2 + 0.5 + sqrt(0.1^2 + 0.05^2) + 0.45 + 0.4 m.
#pragma once

#include <array>
#include <vector>

#include "engine/motion/joints.h"

namespace kpe_test {

using Pose = std::array<std::array<float, 3>, kpe::kNumJoints>;

inline Pose standing_pose() {
  using kpe::Joint;
  Pose p{};
  auto set = [&p](Joint j, float x, float y, float z) { p[kpe::index(j)] = {x, y, z}; };
  set(Joint::pelvis, 0, 0, 1.0f);
  set(Joint::left_hip, -0.1f, 0, 0.95f);
  set(Joint::right_hip, 0.1f, 0, 0.95f);
  set(Joint::left_knee, -0.1f, 0, 0.5f);
  set(Joint::right_knee, 0.1f, 0, 0.5f);
  set(Joint::left_foot, -0.1f, 0, 0.1f);
  set(Joint::right_foot, 0.1f, 0, 0.1f);
  set(Joint::neck, 0, 0, 1.5f);
  set(Joint::left_shoulder, -0.2f, 0, 1.45f);
  set(Joint::right_shoulder, 0.2f, 0, 1.45f);
  set(Joint::head, 0, 0, 1.7f);
  set(Joint::left_elbow, -0.25f, 0, 1.2f);
  set(Joint::right_elbow, 0.25f, 0, 1.2f);
  set(Joint::left_wrist, -0.25f, 0, 1.0f);
  set(Joint::right_wrist, 0.25f, 0, 1.0f);
  set(Joint::left_eye, -0.03f, 0.08f, 1.72f);
  set(Joint::right_eye, 0.03f, 0.08f, 1.72f);
  return p;
}

// Frames [T, 17, 3] of poses.
inline std::vector<float> joints_of(const std::vector<Pose>& poses) {
  std::vector<float> out;
  for (const Pose& p : poses)
    for (const auto& j : p) out.insert(out.end(), j.begin(), j.end());
  return out;
}

}  // namespace kpe_test
