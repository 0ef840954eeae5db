#include "engine/export/pose_solver.h"

#include <algorithm>
#include <cmath>

namespace kpe {
namespace {

// Below this sine of the bend (6 degrees) a limb's bending plane is noise;
// above kFullBend (17 degrees) it orients the limb fully.
constexpr double kNoBend = 0.1, kFullBend = 0.3;

double bend_weight(double sine) {
  const double x = std::clamp((sine - kNoBend) / (kFullBend - kNoBend), 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

Eigen::Vector3d vec(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

PoseSolver::PoseSolver(const KinematicTree& tree, const std::vector<ExportNode>& nodes, const RestSkeleton& rest,
                       UpAxis up)
    : tree_(tree), nodes_(nodes), rest_(rest), eps_(rest.size > 0 ? 1e-6 * rest.size : 1e-12),
      hinges_(nodes.size()), rest_frame_(nodes.size(), Eigen::Matrix3d::Identity()),
      world_(nodes.size(), Eigen::Matrix3d::Identity()), positions_(tree.size()) {
  bool ok = true;
  for (size_t n = 0; n < nodes.size(); ++n)
    if (nodes[n].rule == NodeRule::frame) {
      rest_frame_[n] = pair_frame(rest.position, nodes[n].joint, ok);
      if (!ok) rest_frame_[n] = body_to_output(up);
    }
  // The body's axes at rest: the root's pair frame (the T-pose's axes, or
  // how the body stands in the first frame).
  const Eigen::Matrix3d rest_body = nodes[0].rule == NodeRule::frame ? rest_frame_[0] : body_to_output(up);
  for (size_t n = 0; n < nodes.size(); ++n) {
    const ExportNode& node = nodes[n];
    if (node.rule != NodeRule::bone) continue;
    const int p = node.joint, c = node.bone_child;
    Hinge h;
    int hinge_joint = -1;
    if (vec(tree.hinge_normal[c]).norm() > 0 && tree.children(c).size() == 1) {
      h = {p, c, tree.children(c)[0]};
      hinge_joint = c;
    } else if (vec(tree.hinge_normal[p]).norm() > 0 && tree.parents[p] >= 0) {
      h = {tree.parents[p], p, c};
      hinge_joint = p;
    }
    if (hinge_joint < 0) continue;
    const Eigen::Vector3d d1 = rest.position[h.b] - rest.position[h.a], d2 = rest.position[h.c] - rest.position[h.b];
    Eigen::Vector3d normal = rest_body * vec(tree.hinge_normal[hinge_joint]);
    if (d1.norm() > eps_ && d2.norm() > eps_) {
      const Eigen::Vector3d bent = d1.normalized().cross(d2.normalized());
      if (bent.norm() >= kNoBend) normal = bent.normalized();
    }
    const Eigen::Vector3d u = rest.direction[c];
    normal -= normal.dot(u) * u;
    if (normal.norm() < 1e-3) continue;  // no plane at rest to turn towards
    h.rest_normal = normal.normalized();
    hinges_[n] = h;
  }
}

Eigen::Matrix3d PoseSolver::pair_frame(const std::vector<Eigen::Vector3d>& p, int joint, bool& ok) const {
  const Eigen::Vector3d x = p[tree_.left_child[joint]] - p[tree_.right_child[joint]];
  const int parent = tree_.parents[joint];
  Eigen::Vector3d up = parent >= 0 ? Eigen::Vector3d(p[joint] - p[parent])
                                   : Eigen::Vector3d(p[tree_.root_up_child] - p[joint]);
  ok = x.norm() > eps_;
  if (!ok) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d xn = x.normalized();
  up -= up.dot(xn) * xn;
  ok = up.norm() > eps_;
  if (!ok) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d f;
  f.col(0) = xn;
  f.col(1) = up.normalized();
  f.col(2) = xn.cross(f.col(1));
  return f;
}

Eigen::Matrix3d PoseSolver::bone_rotation(const std::vector<Eigen::Vector3d>& p, size_t n,
                                          const Eigen::Matrix3d& parent) {
  const ExportNode& node = nodes_[n];
  const Eigen::Vector3d carried = parent * rest_.direction[node.bone_child];
  const Eigen::Vector3d bone = p[node.bone_child] - p[node.joint];
  if (bone.norm() <= eps_ || carried.norm() == 0) return parent;  // no direction: no swing
  const Eigen::Vector3d d = bone.normalized();
  const Eigen::Matrix3d world = Eigen::Quaterniond::FromTwoVectors(carried, d).toRotationMatrix() * parent;
  Hinge& h = hinges_[n];
  if (h.a < 0) return world;
  // The hinge axis this frame starts from: the last frame's as it sat in
  // the parent's frame, turned with the parent and onto the bone (a straight
  // limb holds its twist relative to the body), or at first the rest one.
  const Eigen::Vector3d carried_normal = world * h.rest_normal;
  Eigen::Vector3d held = carried_normal;
  if (h.last_normal.norm() > 0) {
    const Eigen::Vector3d turned = parent * h.last_normal;
    const Eigen::Vector3d last = turned - turned.dot(d) * d;
    if (last.norm() > 1e-6) held = last.normalized();
  }
  Eigen::Vector3d reference = held;
  const Eigen::Vector3d d1 = p[h.b] - p[h.a], d2 = p[h.c] - p[h.b];
  if (d1.norm() > eps_ && d2.norm() > eps_) {
    const Eigen::Vector3d bent = d1.normalized().cross(d2.normalized());
    const double weight = bend_weight(bent.norm());
    if (weight > 0) {
      // After the first frame the plane gives the axis's line; its sense
      // stays the held one's, so that a limb bending past straight (an
      // elbow's hyperextension) turns its hinge the other way instead of
      // flipping the bone half a turn.
      Eigen::Vector3d plane = bent.normalized();
      if (h.last_normal.norm() > 0 && plane.dot(held) < 0) plane = -plane;
      const Eigen::Vector3d mixed = weight * plane + (1 - weight) * held;
      if (mixed.norm() > 1e-6) reference = mixed.normalized();
    }
  }
  h.last_normal = parent.transpose() * reference;
  const double angle = std::atan2(d.dot(carried_normal.cross(reference)), carried_normal.dot(reference));
  return Eigen::AngleAxisd(angle, d).toRotationMatrix() * world;
}

const std::vector<Eigen::Matrix3d>& PoseSolver::solve(const float* frame) {
  for (int j = 0; j < tree_.size(); ++j)
    positions_[j] = Eigen::Vector3d(frame[3 * j], frame[3 * j + 1], frame[3 * j + 2]);
  for (size_t n = 0; n < nodes_.size(); ++n) {
    const ExportNode& node = nodes_[n];
    const Eigen::Matrix3d parent = node.parent >= 0 ? world_[node.parent] : Eigen::Matrix3d::Identity();
    switch (node.rule) {
      case NodeRule::inherit:
        world_[n] = parent;
        break;
      case NodeRule::frame: {
        bool ok = true;
        const Eigen::Matrix3d f = pair_frame(positions_, node.joint, ok);
        if (ok) world_[n] = f * rest_frame_[n].transpose();
        else if (first_) world_[n] = parent;  // else: the previous frame's, still in world_[n]
        break;
      }
      case NodeRule::bone:
        world_[n] = bone_rotation(positions_, n, parent);
        break;
    }
  }
  first_ = false;
  return world_;
}

}  // namespace kpe
