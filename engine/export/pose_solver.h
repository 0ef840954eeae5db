// The world rotation of every export node in each frame, solved from joint
// positions so that forward kinematics from the rest skeleton puts every
// bone along its direction in the frame.
//
// The swing of a bone is the shortest rotation taking its direction (as its
// parent's rotation carries the rest direction) to the frame's direction.
// The twist about the bone, which positions do not fix, comes from a
// reference that moves with the body:
// - a branching joint with a left/right pair (the pelvis, the chest, the
//   head) takes the frame of that pair: x along right -> left, y along the
//   spine (the pelvis: towards its spine child; others: from their parent),
//   z = x cross y; its bones then swing from it;
// - the bones next to a hinge (thigh and shin, upper arm and forearm) turn
//   about themselves so that the rest bending plane's normal lands on the
//   hinge axis of the frame: the bending plane's normal once the limb bends
//   by 17 degrees, the last frame's axis carried with the bone below 6
//   degrees (where the plane is noise: a straight limb holds its twist),
//   blended between; after the first frame the axis keeps its sense, so a
//   limb bending past straight turns its hinge backwards;
// - every other bone keeps its parent's twist (no rotation about itself
//   beyond the swing).
// A degenerate reference (a left/right pair at one point, a zero-length
// bone) keeps the previous frame's rotation or the parent's.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "engine/export/export_hierarchy.h"

namespace kpe {

class PoseSolver {
 public:
  PoseSolver(const KinematicTree& tree, const std::vector<ExportNode>& nodes, const RestSkeleton& rest,
             UpAxis up);
  // World rotations of the nodes for one frame of positions [J, 3]; frames
  // must come in order (a degenerate reference keeps the previous one).
  const std::vector<Eigen::Matrix3d>& solve(const float* frame);

 private:
  struct Hinge {
    int a = -1, b = -1, c = -1;  // the plane of bones a -> b -> c
    Eigen::Vector3d rest_normal = Eigen::Vector3d::Zero();  // unit, perpendicular to the node's rest bone
    Eigen::Vector3d last_normal = Eigen::Vector3d::Zero();  // the last frame's hinge axis in its parent's frame; zero before
  };
  Eigen::Matrix3d pair_frame(const std::vector<Eigen::Vector3d>& p, int joint, bool& ok) const;
  Eigen::Matrix3d bone_rotation(const std::vector<Eigen::Vector3d>& p, size_t n, const Eigen::Matrix3d& parent);

  const KinematicTree& tree_;
  const std::vector<ExportNode>& nodes_;
  const RestSkeleton& rest_;
  double eps_;
  std::vector<Hinge> hinges_;              // per node
  std::vector<Eigen::Matrix3d> rest_frame_;  // per node of NodeRule::frame: its pair frame at rest
  std::vector<Eigen::Matrix3d> world_;
  std::vector<Eigen::Vector3d> positions_;
  bool first_ = true;
};

}  // namespace kpe
