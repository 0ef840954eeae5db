#include "engine/motion/kinematic_tree.h"

#include <cmath>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

// T-pose directions in body axes (x left, y up, z forward).
constexpr BodyVector kLeft{1, 0, 0}, kRight{-1, 0, 0}, kUp{0, 1, 0}, kDown{0, -1, 0};
constexpr BodyVector kLeftDown{1, -1, 0}, kRightDown{-1, -1, 0};
constexpr BodyVector kLeftUp{1, 0.3, 0}, kRightUp{-1, 0.3, 0};
constexpr BodyVector kForwardDown{0, -0.5, 1};
constexpr BodyVector kLeftForward{1, 0, 0.7}, kRightForward{-1, 0, 0.7};
// Knees bend backwards (the shin goes -z from a thigh along -y), elbows
// forwards (the forearm goes +z from an upper arm along +-x).
constexpr BodyVector kKneeHinge{1, 0, 0}, kLeftElbowHinge{0, -1, 0}, kRightElbowHinge{0, 1, 0};

BodyVector unit(BodyVector v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (n == 0) return v;
  return {v[0] / n, v[1] / n, v[2] / n};
}

class TreeBuilder {
 public:
  explicit TreeBuilder(std::string skeleton) { tree_.skeleton = std::move(skeleton); }
  int add(std::string name, int parent, BodyVector tpose) {
    tree_.names.push_back(std::move(name));
    tree_.parents.push_back(parent);
    tree_.tpose.push_back(unit(tpose));
    tree_.hinge_normal.push_back({0, 0, 0});
    tree_.left_child.push_back(-1);
    tree_.right_child.push_back(-1);
    return tree_.size() - 1;
  }
  // The hinges of both legs and arms.
  void limbs(int left_knee, int right_knee, int left_elbow, int right_elbow) {
    tree_.hinge_normal[left_knee] = kKneeHinge;
    tree_.hinge_normal[right_knee] = kKneeHinge;
    tree_.hinge_normal[left_elbow] = kLeftElbowHinge;
    tree_.hinge_normal[right_elbow] = kRightElbowHinge;
  }
  void oriented_by(int joint, int left, int right) {
    tree_.left_child[joint] = left;
    tree_.right_child[joint] = right;
  }
  void root_up(int child) { tree_.root_up_child = child; }
  KinematicTree done() { return std::move(tree_); }

 private:
  KinematicTree tree_;
};

// kp17 and kp15: the KP joints in KP order (engine/motion/joints.h), the
// spine one bone from the pelvis to the (upper) neck.
KinematicTree kp_tree(bool eyes) {
  TreeBuilder b(eyes ? "kp17" : "kp15");
  const int pelvis = b.add("pelvis", -1, {0, 0, 0});
  const int lhip = b.add("left_hip", pelvis, kLeftDown), rhip = b.add("right_hip", pelvis, kRightDown);
  const int lknee = b.add("left_knee", lhip, kDown), rknee = b.add("right_knee", rhip, kDown);
  b.add("left_foot", lknee, kDown);
  b.add("right_foot", rknee, kDown);
  const int neck = b.add("neck", pelvis, kUp);
  const int lsh = b.add("left_shoulder", neck, {1, -0.5, 0}), rsh = b.add("right_shoulder", neck, {-1, -0.5, 0});
  const int head = b.add("head", neck, kUp);
  const int lelbow = b.add("left_elbow", lsh, kLeft), relbow = b.add("right_elbow", rsh, kRight);
  b.add("left_wrist", lelbow, kLeft);
  b.add("right_wrist", relbow, kRight);
  b.limbs(lknee, rknee, lelbow, relbow);
  b.oriented_by(pelvis, lhip, rhip);
  b.root_up(neck);
  b.oriented_by(neck, lsh, rsh);
  if (eyes) {
    const int leye = b.add("left_eye", head, {0.3, 0.3, 1}), reye = b.add("right_eye", head, {-0.3, 0.3, 1});
    b.oriented_by(head, leye, reye);
  }
  return b.done();
}

// Three finger joints in a chain from the wrist, per finger in SMPL-H order.
void add_hand(TreeBuilder& b, int wrist, const char* side, bool left) {
  for (const char* finger : {"index", "middle", "pinky", "ring", "thumb"}) {
    const bool thumb = std::string_view(finger) == "thumb";
    const BodyVector dir = thumb ? (left ? kLeftForward : kRightForward) : (left ? kLeft : kRight);
    int parent = wrist;
    for (int k = 1; k <= 3; ++k)
      parent = b.add(std::string(side) + "_" + finger + std::to_string(k), parent, dir);
  }
}

enum class SmplExtras { none, hands_joints, fingers, head_and_fingers, head };

// The 22 SMPL body joints (HumanML3D's), then what each model adds: SMPL's
// two hand joints, SMPL-H's 30 finger joints, SMPL-X's jaw and eyes (named
// as the smpl naming's eyes, so that `kpe import` reads them back) and
// fingers.
KinematicTree smpl_tree(const std::string& name, SmplExtras extras) {
  TreeBuilder b(name);
  const int pelvis = b.add("pelvis", -1, {0, 0, 0});
  const int lhip = b.add("left_hip", pelvis, kLeftDown), rhip = b.add("right_hip", pelvis, kRightDown);
  const int spine1 = b.add("spine1", pelvis, kUp);
  const int lknee = b.add("left_knee", lhip, kDown), rknee = b.add("right_knee", rhip, kDown);
  const int spine2 = b.add("spine2", spine1, kUp);
  const int lankle = b.add("left_ankle", lknee, kDown), rankle = b.add("right_ankle", rknee, kDown);
  const int spine3 = b.add("spine3", spine2, kUp);
  b.add("left_foot", lankle, kForwardDown);
  b.add("right_foot", rankle, kForwardDown);
  const int neck = b.add("neck", spine3, kUp);
  const int lcollar = b.add("left_collar", spine3, kLeftUp), rcollar = b.add("right_collar", spine3, kRightUp);
  const int head = b.add("head", neck, kUp);
  const int lsh = b.add("left_shoulder", lcollar, kLeft), rsh = b.add("right_shoulder", rcollar, kRight);
  const int lelbow = b.add("left_elbow", lsh, kLeft), relbow = b.add("right_elbow", rsh, kRight);
  const int lwrist = b.add("left_wrist", lelbow, kLeft), rwrist = b.add("right_wrist", relbow, kRight);
  b.limbs(lknee, rknee, lelbow, relbow);
  b.oriented_by(pelvis, lhip, rhip);
  b.root_up(spine1);
  b.oriented_by(spine3, lcollar, rcollar);
  if (extras == SmplExtras::hands_joints) {
    b.add("left_hand", lwrist, kLeft);
    b.add("right_hand", rwrist, kRight);
  }
  if (extras == SmplExtras::head || extras == SmplExtras::head_and_fingers) {
    b.add("jaw", head, kForwardDown);
    const int leye = b.add("left_eye", head, {0.3, 0.3, 1}), reye = b.add("right_eye", head, {-0.3, 0.3, 1});
    b.oriented_by(head, leye, reye);
  }
  if (extras == SmplExtras::fingers || extras == SmplExtras::head_and_fingers) {
    add_hand(b, lwrist, "left", true);
    add_hand(b, rwrist, "right", false);
  }
  return b.done();
}

}  // namespace

std::vector<int> KinematicTree::children(int joint) const {
  std::vector<int> out;
  for (int j = 0; j < size(); ++j)
    if (parents[j] == joint) out.push_back(j);
  return out;
}

const KinematicTree& kinematic_tree(const Skeleton& skeleton, int num_joints) {
  static const KinematicTree kp17 = kp_tree(true), kp15 = kp_tree(false);
  static const KinematicTree humanml3d = smpl_tree("humanml3d", SmplExtras::none);
  static const KinematicTree smpl = smpl_tree("smpl", SmplExtras::hands_joints);
  static const KinematicTree smplh = smpl_tree("smplh", SmplExtras::fingers);
  static const KinematicTree smplx25 = smpl_tree("smplx", SmplExtras::head);
  static const KinematicTree smplx55 = smpl_tree("smplx", SmplExtras::head_and_fingers);
  for (const KinematicTree* tree : {&kp17, &kp15, &humanml3d, &smpl, &smplh, &smplx25, &smplx55})
    if (tree->skeleton == skeleton.name && tree->size() == num_joints) return *tree;
  throw InputError("skeleton " + shown_text(skeleton.name) + " of " + std::to_string(num_joints) +
                   " joints has no kinematic tree in kpe (trees: kp17, kp15, humanml3d, smpl, smplh, smplx of 25 "
                   "or 55 joints; smplx's 127 adds face landmarks that hang from no bone)");
}

}  // namespace kpe
