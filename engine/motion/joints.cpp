#include "engine/motion/joints.h"

namespace kpe {
namespace {

constexpr std::array<std::string_view, kNumJoints> kIds = {
    "pelvis",     "left_hip",       "right_hip",      "left_knee",  "right_knee",
    "left_foot",  "right_foot",     "neck",           "left_shoulder",
    "right_shoulder", "head",       "left_elbow",     "right_elbow", "left_wrist",
    "right_wrist", "left_eye",      "right_eye"};

constexpr std::array<std::string_view, kNumJoints> kTexts = {
    "pelvis",     "left hip",       "right hip",      "left knee",  "right knee",
    "left foot",  "right foot",     "neck",           "left shoulder",
    "right shoulder", "head",       "left elbow",     "right elbow", "left wrist",
    "right wrist", "left eye",      "right eye"};

}  // namespace

std::string_view joint_text(Joint j) { return kTexts.at(index(j)); }
std::string_view joint_id(Joint j) { return kIds.at(index(j)); }

}  // namespace kpe
