#include "engine/import/bvh_units.h"

#include <cmath>
#include <vector>

namespace kpe {
namespace {

// The chain of joints from `joint` up to its root, `joint` first.
std::vector<int> ancestry(const BvhMotion& motion, int joint) {
  std::vector<int> chain;
  for (int j = joint; j >= 0; j = motion.joints[j].parent) chain.push_back(j);
  return chain;
}

double bone_length(const BvhJoint& joint) {
  return std::hypot(joint.offset[0], joint.offset[1], joint.offset[2]);
}

// Sum of the bone lengths on the path between two joints of one hierarchy.
double path_length(const BvhMotion& motion, int a, int b) {
  const std::vector<int> up_a = ancestry(motion, a), up_b = ancestry(motion, b);
  // Drop the shared ancestors: the path turns at the deepest one.
  size_t ia = up_a.size(), ib = up_b.size();
  while (ia > 0 && ib > 0 && up_a[ia - 1] == up_b[ib - 1]) --ia, --ib;
  double length = 0.0;
  for (size_t k = 0; k < ia; ++k) length += bone_length(motion.joints[up_a[k]]);
  for (size_t k = 0; k < ib; ++k) length += bone_length(motion.joints[up_b[k]]);
  return length;
}

}  // namespace

double bvh_standing_height(const BvhMotion& motion, const KpSelection& selection) {
  const auto& kp = selection.skeleton->kp_index;
  int head = selection.source_index[kp[index(Joint::head)]];
  for (size_t j = 0; j < motion.joints.size(); ++j)
    if (motion.joints[j].end_site && motion.joints[j].parent == head) head = static_cast<int>(j);
  const int left = selection.source_index[kp[index(Joint::left_foot)]];
  const int right = selection.source_index[kp[index(Joint::right_foot)]];
  return 0.5 * (path_length(motion, head, left) + path_length(motion, head, right));
}

}  // namespace kpe
