#include "engine/export/export_hierarchy.h"

#include <cmath>
#include <functional>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {

RestPose rest_pose_from_id(std::string_view id) {
  if (id == "first-frame") return RestPose::first_frame;
  if (id == "tpose") return RestPose::tpose;
  throw Error("unknown rest pose " + shown_text(id) + " (expected first-frame or tpose)");
}

std::vector<ExportNode> export_nodes(const KinematicTree& tree) {
  std::vector<ExportNode> nodes;
  const std::function<void(int, int)> add_joint = [&](int joint, int parent_node) {
    const std::vector<int> children = tree.children(joint);
    ExportNode node{tree.names[joint], parent_node, joint};
    if (children.size() == 1) {
      node.rule = NodeRule::bone;
      node.bone_child = children[0];
    } else if (children.size() > 1 && tree.left_child[joint] >= 0) {
      node.rule = NodeRule::frame;
    }
    const int self = static_cast<int>(nodes.size());
    nodes.push_back(node);
    if (children.size() == 1) return add_joint(children[0], self);
    for (int child : children) {
      const int bone = static_cast<int>(nodes.size());
      nodes.push_back({tree.names[joint] + "_to_" + tree.names[child], self, joint, true, NodeRule::bone, child});
      add_joint(child, bone);
    }
  };
  add_joint(0, -1);
  return nodes;
}

Eigen::Matrix3d body_to_output(UpAxis up) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  if (up == UpAxis::z) m << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return m;
}

RestSkeleton rest_skeleton(const KinematicTree& tree, const float* joints, int64_t frames, RestPose rest,
                           UpAxis up) {
  const int J = tree.size();
  const auto at = [&](int64_t t, int j) {
    const float* p = joints + (t * J + j) * 3;
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  const Eigen::Matrix3d axes = body_to_output(up);
  RestSkeleton s;
  s.length.assign(J, 0.0);
  s.direction.assign(J, Eigen::Vector3d::Zero());
  s.position.assign(J, Eigen::Vector3d::Zero());
  for (int j = 1; j < J; ++j) {
    const int p = tree.parents[j];
    double sum = 0;
    for (int64_t t = 0; t < frames; ++t) sum += (at(t, j) - at(t, p)).norm();
    s.length[j] = frames > 0 ? sum / static_cast<double>(frames) : 0.0;
    s.size += s.length[j];
  }
  for (int j = 1; j < J; ++j) {
    const int p = tree.parents[j];
    const Eigen::Vector3d tpose = axes * Eigen::Vector3d(tree.tpose[j][0], tree.tpose[j][1], tree.tpose[j][2]);
    Eigen::Vector3d dir = tpose;
    if (rest == RestPose::first_frame && frames > 0) {
      const Eigen::Vector3d bone = at(0, j) - at(0, p);
      // A bone shorter than a millionth of the body has no direction worth keeping.
      if (bone.norm() > 1e-6 * s.size) dir = bone.normalized();
    }
    s.direction[j] = dir;
    s.position[j] = s.position[p] + s.length[j] * dir;
  }
  return s;
}

}  // namespace kpe
