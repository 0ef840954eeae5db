// The BVH hierarchy of a kinematic tree and its rest pose.
//
// Every skeleton joint is a BVH joint. A joint of one child turns that bone;
// a joint of several children (the pelvis: the hips and the spine) cannot
// point every bone the way the motion does with one rotation, since what
// hangs from it is not rigid (the spine bends relative to the hips), so
// each of its bones hangs from a zero-offset joint of its own,
// "PARENT_to_CHILD", that turns that bone alone, and the branching joint
// keeps the orientation of its left/right pair (the hips' left-right axis).
// Leaves (feet, wrists, head) get an End Site. With every bone turned on
// its own, the exported positions equal the input wherever the bone lengths
// are constant.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/conform.h"
#include "engine/motion/kinematic_tree.h"

namespace kpe {

// The rest pose's bone directions: each bone's direction in the first frame,
// or the canonical T-pose of the tree (engine/motion/kinematic_tree.h).
enum class RestPose { first_frame, tpose };
RestPose rest_pose_from_id(std::string_view id);  // "first-frame" or "tpose"; throws kpe::Error

enum class NodeRule {
  bone,     // points the bone to `bone_child` (swing) with a twist of its hinge, if any
  frame,    // the orientation of the left/right pair of its joint
  inherit,  // its parent's orientation (leaves, a wrist with fingers)
};

struct ExportNode {
  std::string name;
  int parent = -1;      // node index, parents first, in BVH file order (depth first)
  int joint = -1;       // the skeleton joint at the node's position
  bool bone_node = false;  // a PARENT_to_CHILD joint: zero offset, at `joint`
  NodeRule rule = NodeRule::inherit;
  int bone_child = -1;  // NodeRule::bone: the bone runs joint -> bone_child
};

// Nodes in depth-first order (the order a BVH file writes them).
std::vector<ExportNode> export_nodes(const KinematicTree& tree);

// Where the tree's body axes (x left, y up, z forward) lie in the output:
// the identity for y up, and for z up the rotation kpe import undoes
// ((x, y, z) -> (x, -z, y), engine/motion/conform.h).
Eigen::Matrix3d body_to_output(UpAxis up);

struct RestSkeleton {
  std::vector<double> length;              // [J] mean length of the bone parent -> joint (0 for the root)
  std::vector<Eigen::Vector3d> direction;  // [J] its unit direction at rest (zero for the root)
  std::vector<Eigen::Vector3d> position;   // [J] rest positions, the root at the origin
  double size = 0;                         // sum of the lengths: the scale of tolerances
};

// From positions [frames, J, 3] (finite, in the output's axes and units):
// each bone's mean length over the frames and its direction in the rest
// pose. A bone of zero length in the first frame takes its T-pose direction.
RestSkeleton rest_skeleton(const KinematicTree& tree, const float* joints, int64_t frames, RestPose rest,
                           UpAxis up);

}  // namespace kpe
