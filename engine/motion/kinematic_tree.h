// The kinematic tree of each array skeleton: which joint hangs from which,
// the bone directions of a canonical T-pose, the hinges (knees, elbows) and
// the left/right pairs that give a branching joint its orientation. What a
// BVH export needs to turn joint positions into a hierarchy with rotations
// (engine/export/).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/motion/skeleton.h"

namespace kpe {

// Body axes of the canonical T-pose: x the body's left, y up, z forward
// (right-handed: left x up = forward), the BVH convention of a character
// facing +z.
using BodyVector = std::array<double, 3>;

struct KinematicTree {
  std::string skeleton;
  // Per joint, in array order. Joint 0 is the root; every other parent
  // precedes its child. Names are the ones `kpe import` reads back (the
  // SMPL naming of engine/import/joint_map.cpp for the KP joints).
  std::vector<std::string> names;
  std::vector<int> parents;             // -1 for the root
  std::vector<BodyVector> tpose;        // unit direction parent -> joint in the T-pose; zero for the root
  // A hinge (knee, elbow): the normal of its bending plane in the T-pose,
  // upper bone x lower bone when it bends; zero for other joints.
  std::vector<BodyVector> hinge_normal;
  // A joint of several children: the two whose left-right axis orients it
  // (the hips for the pelvis, the shoulders or collars for the chest), -1
  // when it has none (a wrist with fingers: it keeps its parent's frame).
  std::vector<int> left_child, right_child;
  // The root's up reference: the child its spine starts with.
  int root_up_child = -1;

  int size() const { return static_cast<int>(names.size()); }
  std::vector<int> children(int joint) const;
};

// The tree of `skeleton` for arrays of `num_joints` joints: kp17, kp15,
// humanml3d (22), smpl (24), smplh (52), smplx (25, 55). Throws InputError
// for smplx's 127 (its 72 face and contour landmarks hang from no bone).
const KinematicTree& kinematic_tree(const Skeleton& skeleton, int num_joints);

}  // namespace kpe
