#include "engine/motion/motion.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {

void MotionBatch::append(std::string name, std::span<const float> kp_joints, std::string text) {
  if (kp_joints.size() % (kNumJoints * 3) != 0)
    throw Error("sequence " + shown_text(name) + ": joint array is not a multiple of 17 x 3 floats");
  joints.insert(joints.end(), kp_joints.begin(), kp_joints.end());
  offsets.push_back(offsets.back() + static_cast<int64_t>(kp_joints.size() / (kNumJoints * 3)));
  names.push_back(std::move(name));
  if (!text.empty() || !texts.empty()) {
    texts.resize(names.size() - 1);
    texts.push_back(std::move(text));
  }
}

}  // namespace kpe
