// The 17 joints Kinematic Phrases are defined on, in the kp17 array order.
#pragma once

#include <array>
#include <string_view>

namespace kpe {

enum class Joint : int {
  pelvis, left_hip, right_hip, left_knee, right_knee, left_foot, right_foot,
  neck, left_shoulder, right_shoulder, head, left_elbow, right_elbow,
  left_wrist, right_wrist, left_eye, right_eye,
  none = -1,
};

inline constexpr int kNumJoints = 17;

// Human-readable name as used in phrase texts ("left wrist").
std::string_view joint_text(Joint j);
// Identifier form ("left_wrist").
std::string_view joint_id(Joint j);

inline constexpr int index(Joint j) { return static_cast<int>(j); }

}  // namespace kpe
