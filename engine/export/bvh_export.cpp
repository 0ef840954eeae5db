#include "engine/export/bvh_export.h"

#include "engine/export/euler_zxy.h"
#include "engine/export/pose_solver.h"

namespace kpe {
namespace {

// A leaf's End Site: a quarter of its bone further along it, so that DCC
// tools draw the last bone with a length.
constexpr double kEndSiteFraction = 0.25;

std::array<float, 3> as_offset(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

}  // namespace

BvhMotion export_bvh(const KinematicTree& tree, const float* joints, int64_t frames, double fps, RestPose rest,
                     UpAxis up) {
  const std::vector<ExportNode> nodes = export_nodes(tree);
  const RestSkeleton skeleton = rest_skeleton(tree, joints, frames, rest, up);
  BvhMotion motion;
  std::vector<int> joint_of_node(nodes.size());
  std::vector<bool> has_child(nodes.size(), false);
  for (const ExportNode& node : nodes)
    if (node.parent >= 0) has_child[node.parent] = true;
  for (size_t n = 0; n < nodes.size(); ++n) {
    const ExportNode& node = nodes[n];
    BvhJoint joint;
    joint.name = node.name;
    joint.parent = node.parent >= 0 ? joint_of_node[node.parent] : -1;
    if (node.parent >= 0 && !node.bone_node)
      joint.offset = as_offset(skeleton.length[node.joint] * skeleton.direction[node.joint]);
    if (node.parent < 0)
      joint.channels = {BvhChannel::x_position, BvhChannel::y_position, BvhChannel::z_position};
    for (BvhChannel c : {BvhChannel::z_rotation, BvhChannel::x_rotation, BvhChannel::y_rotation})
      joint.channels.push_back(c);
    joint.first_column = motion.columns;
    motion.columns += static_cast<int>(joint.channels.size());
    joint_of_node[n] = static_cast<int>(motion.joints.size());
    motion.joints.push_back(joint);
    if (!has_child[n]) {
      BvhJoint end;
      end.name = node.name + "_End";
      end.parent = joint_of_node[n];
      end.end_site = true;
      end.first_column = motion.columns;
      const int j = node.joint;
      if (j > 0) end.offset = as_offset(kEndSiteFraction * skeleton.length[j] * skeleton.direction[j]);
      motion.joints.push_back(end);
    }
  }
  motion.frames = frames;
  motion.fps = fps;
  motion.frame_time = 1.0 / fps;
  motion.values.resize(static_cast<size_t>(frames) * motion.columns);
  PoseSolver solver(tree, nodes, skeleton, up);
  std::vector<EulerZxy> previous(nodes.size(), EulerZxy{0, 0, 0});
  for (int64_t t = 0; t < frames; ++t) {
    const float* frame = joints + t * tree.size() * 3;
    const std::vector<Eigen::Matrix3d>& world = solver.solve(frame);
    float* row = motion.values.data() + t * motion.columns;
    int column = 0;
    for (size_t n = 0; n < nodes.size(); ++n) {
      if (nodes[n].parent < 0)
        for (int k = 0; k < 3; ++k) row[column++] = frame[3 * nodes[n].joint + k];
      const Eigen::Matrix3d local =
          nodes[n].parent >= 0 ? Eigen::Matrix3d(world[nodes[n].parent].transpose() * world[n]) : world[n];
      previous[n] = euler_zxy_near(local, previous[n]);
      for (int k = 0; k < 3; ++k) row[column++] = static_cast<float>(previous[n][k]);
    }
  }
  return motion;
}

}  // namespace kpe
