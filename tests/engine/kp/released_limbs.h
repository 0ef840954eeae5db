// The oracle's limb vectors, as the released code defines them: a table of
// its own, apart from the engine's (engine/kp/catalog.cpp), so that the
// oracle of test_extract_oracle.cpp can disagree with a wrong limb table.
#pragma once

#include <gtest/gtest.h>

#include <string_view>

#include "engine/kp/catalog.h"
#include "engine/motion/joints.h"

namespace kpe_test {

using kpe::Joint;
using kpe::Limb;

// Limb vectors as the released code defines them (JOI2KP in kp.py of
// Foruck/Kinematic-Phrases), by name, not from engine/kp/catalog.cpp: eleven
// segments, each x_first - x_second of two joints (its `limbs`), and each
// limb angle's two segments v1, v2 (its `fullLimbs`; v2 is the one it
// normalises). Looked up through the names the catalog gives its limbs and
// joints, so that a wrong limb table in the engine disagrees with this one.
struct NamedSegment {
  std::string_view name, first, second;
};
constexpr NamedSegment kReleasedSegments[] = {
    {"left lower arm", "left wrist", "left elbow"},    {"left upper arm", "left shoulder", "left elbow"},
    {"left shank", "left foot", "left knee"},          {"left thigh", "left hip", "left knee"},
    {"left body", "left shoulder", "left hip"},        {"right lower arm", "right wrist", "right elbow"},
    {"right upper arm", "right shoulder", "right elbow"}, {"right shank", "right foot", "right knee"},
    {"right thigh", "right hip", "right knee"},        {"right body", "right shoulder", "right hip"},
    {"upper body", "pelvis", "neck"},
};
struct NamedAngle {
  std::string_view limb, v1, v2;
};
constexpr NamedAngle kReleasedAngles[] = {
    {"left arm", "left lower arm", "left upper arm"},     {"left leg", "left shank", "left thigh"},
    {"left upper arm", "left body", "left upper arm"},    {"left thigh", "upper body", "left thigh"},
    {"right arm", "right lower arm", "right upper arm"},  {"right leg", "right shank", "right thigh"},
    {"right upper arm", "right body", "right upper arm"}, {"right thigh", "upper body", "right thigh"},
};

inline Joint joint_named(std::string_view text) {
  for (int j = 0; j < kpe::kNumJoints; ++j)
    if (kpe::joint_text(static_cast<Joint>(j)) == text) return static_cast<Joint>(j);
  ADD_FAILURE() << "no joint named " << text;
  return Joint::pelvis;
}

inline const NamedSegment& segment_named(std::string_view name) {
  for (const NamedSegment& segment : kReleasedSegments)
    if (segment.name == name) return segment;
  ADD_FAILURE() << "no segment named " << name;
  return kReleasedSegments[0];
}

// (v1, v2) with "a-b" meaning x_a - x_b.
struct LimbDef {
  Joint v1a, v1b, v2a, v2b;
};
inline LimbDef limb_def(Limb limb) {
  for (const NamedAngle& angle : kReleasedAngles) {
    if (angle.limb != kpe::limb_text(limb)) continue;
    const NamedSegment &v1 = segment_named(angle.v1), &v2 = segment_named(angle.v2);
    return {joint_named(v1.first), joint_named(v1.second), joint_named(v2.first), joint_named(v2.second)};
  }
  ADD_FAILURE() << "no released limb angle named " << kpe::limb_text(limb);
  return {};
}


}  // namespace kpe_test
