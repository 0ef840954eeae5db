#include "engine/import/humanml3d_features.h"

#include <array>
#include <cmath>
#include <string>

#include "engine/base/error.h"

namespace kpe {
namespace {

using Vec3 = std::array<double, 3>;

// A rotation about +y, as HumanML3D's quaternions (cos a, 0, sin a, 0): a
// is half the rotation angle.
struct YawQuat {
  double w, y;
  static YawQuat of_half_angle(double a) { return {std::cos(a), std::sin(a)}; }
  YawQuat inverse() const { return {w, -y}; }
};

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// HumanML3D's qrot: v + 2 (w (u x v) + u x (u x v)), u the vector part.
Vec3 qrot(const YawQuat& q, const Vec3& v) {
  const Vec3 u{0.0, q.y, 0.0};
  const Vec3 uv = cross(u, v);
  const Vec3 uuv = cross(u, uv);
  return {v[0] + 2 * (q.w * uv[0] + uuv[0]), v[1] + 2 * (q.w * uv[1] + uuv[1]),
          v[2] + 2 * (q.w * uv[2] + uuv[2])};
}

Vec3 joint_at(const float* joints, int64_t frame, int joint) {
  const float* p = joints + (frame * kHumanml3dJoints + joint) * 3;
  return {p[0], p[1], p[2]};
}

// SMPL-22 joints that give the facing direction (HumanML3D's face_joint_indx).
constexpr int kRightHip = 2, kLeftHip = 1, kRightShoulder = 17, kLeftShoulder = 16;

// The half angle of the root quaternion that turns the frame's forward
// direction into +z: HumanML3D's qbetween(forward, +z) with forward =
// normalize(y x across), written as an angle.
double facing_half_angle(const float* joints, int64_t frame) {
  const Vec3 rh = joint_at(joints, frame, kRightHip), lh = joint_at(joints, frame, kLeftHip);
  const Vec3 rs = joint_at(joints, frame, kRightShoulder), ls = joint_at(joints, frame, kLeftShoulder);
  const Vec3 across{rh[0] - lh[0] + rs[0] - ls[0], 0.0, rh[2] - lh[2] + rs[2] - ls[2]};
  const Vec3 forward = cross({0.0, 1.0, 0.0}, across);  // only x and z are non-zero
  // Turning (fx, fz) into (0, 1) about +y is the angle atan2(-fx, fz).
  return 0.5 * std::atan2(-forward[0], forward[2]);
}

}  // namespace

void denormalize_features(std::span<float> features, int width, std::span<const float> mean,
                          std::span<const float> std) {
  if (static_cast<int>(mean.size()) != width || static_cast<int>(std.size()) != width)
    throw InputError("HumanML3D normalisation: mean has " + std::to_string(mean.size()) +
                     " and std " + std::to_string(std.size()) + " columns, the features " +
                     std::to_string(width));
  for (size_t i = 0; i < features.size(); ++i) {
    const size_t c = i % static_cast<size_t>(width);
    features[i] = features[i] * std[c] + mean[c];
  }
}

std::vector<float> recover_from_ric(const float* features, int64_t frames, int width) {
  if (width < kHumanml3dRootRicWidth)
    throw InputError("HumanML3D features: rows of " + std::to_string(width) + " columns, need at least " +
                     std::to_string(kHumanml3dRootRicWidth));
  std::vector<float> joints(static_cast<size_t>(frames) * kHumanml3dJoints * 3);
  double angle = 0.0;       // sum of the yaw velocities of the frames before
  Vec3 root{0.0, 0.0, 0.0};  // cumulative sum of the rotated root velocities
  for (int64_t t = 0; t < frames; ++t) {
    const float* d = features + t * width;
    const YawQuat to_world = YawQuat::of_half_angle(angle).inverse();
    if (t > 0) {
      // The velocity of the frame before, turned by this frame's rotation,
      // as recover_root_rot_pos does.
      const float* before = d - width;
      const Vec3 step = qrot(to_world, {before[1], 0.0, before[2]});
      root[0] += step[0];
      root[2] += step[2];
    }
    float* out = joints.data() + t * kHumanml3dJoints * 3;
    out[0] = static_cast<float>(root[0]);
    out[1] = d[3];
    out[2] = static_cast<float>(root[2]);
    for (int j = 1; j < kHumanml3dJoints; ++j) {
      const float* ric = d + 4 + (j - 1) * 3;
      const Vec3 p = qrot(to_world, {ric[0], ric[1], ric[2]});
      out[j * 3 + 0] = static_cast<float>(p[0] + root[0]);
      out[j * 3 + 1] = static_cast<float>(p[1]);
      out[j * 3 + 2] = static_cast<float>(p[2] + root[2]);
    }
    angle += d[0];
  }
  return joints;
}

std::vector<float> root_ric_features(const float* joints, int64_t frames) {
  if (frames < 2)
    throw InputError("HumanML3D features: " + std::to_string(frames) + " frames of joints, need at least 2");
  std::vector<float> features(static_cast<size_t>(frames - 1) * kHumanml3dRootRicWidth);
  for (int64_t t = 0; t + 1 < frames; ++t) {
    const double a = facing_half_angle(joints, t), a_next = facing_half_angle(joints, t + 1);
    const YawQuat q = YawQuat::of_half_angle(a), q_next = YawQuat::of_half_angle(a_next);
    const Vec3 root = joint_at(joints, t, 0), root_next = joint_at(joints, t + 1, 0);
    float* d = features.data() + t * kHumanml3dRootRicWidth;
    // arcsin of the y part of q_next * q^-1 = (cos, 0, sin, 0)(a_next - a),
    // as HumanML3D takes it, but with the product's sign chosen so that w >= 0
    // (HumanML3D issue #156): where the facing crosses -z between two frames
    // the half angles wrap by pi and the raw product has w < 0, whose arcsin
    // flips the turn's sign for that frame in HumanML3D's own features.
    const double delta = a_next - a;
    d[0] = static_cast<float>(std::asin(std::cos(delta) < 0 ? -std::sin(delta) : std::sin(delta)));
    const Vec3 velocity = qrot(q_next, {root_next[0] - root[0], root_next[1] - root[1], root_next[2] - root[2]});
    d[1] = static_cast<float>(velocity[0]);
    d[2] = static_cast<float>(velocity[2]);
    d[3] = static_cast<float>(root[1]);
    for (int j = 1; j < kHumanml3dJoints; ++j) {
      const Vec3 p = joint_at(joints, t, j);
      const Vec3 local = qrot(q, {p[0] - root[0], p[1], p[2] - root[2]});
      for (int c = 0; c < 3; ++c) d[4 + (j - 1) * 3 + c] = static_cast<float>(local[c]);
    }
  }
  return features;
}

}  // namespace kpe
