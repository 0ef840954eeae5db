#include "engine/import/body_model.h"

#include <cmath>

#include "engine/base/error.h"

namespace kpe {
namespace {

// The root's parent as stored: -1 in int arrays, 2^32 - 1 in uint32 ones.
constexpr double kRootParentUint32 = 4294967295.0;
// SMPL-X's joint count: the most any recognised model has.
constexpr int kMaxJoints = 55;

BodyModelKind kind_from_joints(int joints, const std::string& source) {
  for (BodyModelKind k : {BodyModelKind::smpl, BodyModelKind::smplh, BodyModelKind::smplx})
    if (body_model_joints(k) == joints) return k;
  throw InputError(source + ": array 'J_regressor' has " + std::to_string(joints) +
                   " joints, not an SMPL (24), SMPL+H (52) or SMPL-X (55) model");
}

}  // namespace

std::string_view body_model_kind_id(BodyModelKind kind) {
  switch (kind) {
    case BodyModelKind::smpl: return "smpl";
    case BodyModelKind::smplh: return "smplh";
    case BodyModelKind::smplx: return "smplx";
  }
  return "";
}

int body_model_joints(BodyModelKind kind) {
  switch (kind) {
    case BodyModelKind::smpl: return 24;
    case BodyModelKind::smplh: return 52;
    case BodyModelKind::smplx: return 55;
  }
  return 0;
}

std::array<double, 9> rodrigues(const double* w) {
  const double t = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  if (t < 1e-8) return {1.0, -w[2], w[1], w[2], 1.0, -w[0], -w[1], w[0], 1.0};
  const double x = w[0] / t, y = w[1] / t, z = w[2] / t;
  const double s = std::sin(t), c = std::cos(t), v = 1.0 - c;
  // I + s K + v K^2 with K^2 = u u^T - I, written out.
  return {c + v * x * x,     v * x * y - s * z, v * x * z + s * y,
          v * x * y + s * z, c + v * y * y,     v * y * z - s * x,
          v * x * z - s * y, v * y * z + s * x, c + v * z * z};
}

BodyModel::BodyModel(const NamedArrays& arrays, std::string source) : source_(std::move(source)) {
  const Array& v_template = require_shape(arrays, "v_template", {-1, 3}, source_);
  num_vertices_ = static_cast<int>(v_template.shape[0]);
  const Array& shapedirs = require_shape(arrays, "shapedirs", {num_vertices_, 3, -1}, source_);
  num_betas_ = static_cast<int>(shapedirs.shape[2]);
  const Array& regressor = require_array(arrays, "J_regressor", source_);
  if (regressor.shape.size() != 2)
    throw InputError(source_ + ": array 'J_regressor' has shape " + shape_text(regressor.shape) +
                     ", expected [J, V] (dense)");
  num_joints_ = static_cast<int>(regressor.shape[0]);
  kind_ = kind_from_joints(num_joints_, source_);
  if (regressor.shape[1] != num_vertices_)
    throw InputError(source_ + ": array 'J_regressor' has " + std::to_string(regressor.shape[1]) +
                     " columns, but 'v_template' has " + std::to_string(num_vertices_) + " vertices");
  const Array& kintree = require_shape(arrays, "kintree_table", {2, num_joints_}, source_);

  parents_.assign(num_joints_, -1);
  has_children_.assign(num_joints_, 0);
  const double root = kintree.data[0];
  if (root != -1.0 && root != kRootParentUint32)
    throw InputError(source_ + ": array 'kintree_table': joint 0 has parent " + std::to_string(root) +
                     ", expected -1 (the root)");
  for (int k = 0; k < num_joints_; ++k) {
    if (kintree.data[num_joints_ + k] != k)
      throw InputError(source_ + ": array 'kintree_table': row 1 column " + std::to_string(k) + " holds " +
                       std::to_string(kintree.data[num_joints_ + k]) + ", expected the joint index " +
                       std::to_string(k));
    if (k == 0) continue;
    const double p = kintree.data[k];
    if (!(p >= 0 && p < k && p == std::floor(p)))
      throw InputError(source_ + ": array 'kintree_table': joint " + std::to_string(k) + " has parent " +
                       std::to_string(p) + ", expected a joint before it");
    parents_[k] = static_cast<int>(p);
    has_children_[parents_[k]] = 1;
  }

  const int64_t B = num_betas_;
  template_joints_.assign(static_cast<size_t>(num_joints_) * 3, 0.0);
  joint_shapedirs_.assign(static_cast<size_t>(num_joints_) * 3 * B, 0.0);
  for (int j = 0; j < num_joints_; ++j)
    for (int v = 0; v < num_vertices_; ++v) {
      const double r = regressor.data[static_cast<size_t>(j) * num_vertices_ + v];
      if (r == 0.0) continue;  // regressors are sparse: a few vertices per joint
      for (int a = 0; a < 3; ++a) {
        template_joints_[j * 3 + a] += r * v_template.data[v * 3 + a];
        const double* dirs = &shapedirs.data[(static_cast<size_t>(v) * 3 + a) * B];
        double* out = &joint_shapedirs_[(static_cast<size_t>(j) * 3 + a) * B];
        for (int64_t b = 0; b < B; ++b) out[b] += r * dirs[b];
      }
    }
}

std::vector<double> BodyModel::rest_joints(std::span<const double> betas) const {
  const size_t used = std::min(betas.size(), static_cast<size_t>(num_betas_));
  std::vector<double> joints = template_joints_;
  for (size_t i = 0; i < joints.size(); ++i) {
    const double* dirs = &joint_shapedirs_[i * num_betas_];
    for (size_t b = 0; b < used; ++b) joints[i] += dirs[b] * betas[b];
  }
  return joints;
}

void BodyModel::pose_frame(const double* rest, const double* pose, const double* trans, double* out) const {
  // Global rotation of each joint; the translation of G_k is the posed joint.
  std::array<std::array<double, 9>, kMaxJoints> global;
  global[0] = rodrigues(pose);
  for (int a = 0; a < 3; ++a) out[a] = rest[a];
  for (int k = 1; k < num_joints_; ++k) {
    const int p = parents_[k];
    const double* Rp = global[p].data();
    const double d[3] = {rest[k * 3] - rest[p * 3], rest[k * 3 + 1] - rest[p * 3 + 1],
                         rest[k * 3 + 2] - rest[p * 3 + 2]};
    for (int a = 0; a < 3; ++a)
      out[k * 3 + a] = out[p * 3 + a] + Rp[a * 3] * d[0] + Rp[a * 3 + 1] * d[1] + Rp[a * 3 + 2] * d[2];
    if (!has_children_[k]) continue;
    const std::array<double, 9> R = rodrigues(pose + k * 3);
    double* G = global[k].data();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        G[r * 3 + c] = Rp[r * 3] * R[c] + Rp[r * 3 + 1] * R[3 + c] + Rp[r * 3 + 2] * R[6 + c];
  }
  for (int k = 0; k < num_joints_; ++k)
    for (int a = 0; a < 3; ++a) out[k * 3 + a] += trans[a];
}

std::vector<float> BodyModel::pose_frames(std::span<const double> rest, std::span<const double> poses,
                                          std::span<const double> trans, int64_t frames,
                                          int pose_width) const {
  if (pose_width != num_joints_ * 3)
    throw InputError(source_ + ": a pose of " + std::to_string(pose_width) + " values does not fit this " +
                     std::string(body_model_kind_id(kind_)) + " model's " + std::to_string(num_joints_) +
                     " joints (" + std::to_string(num_joints_ * 3) + " values)");
  if (rest.size() != static_cast<size_t>(num_joints_) * 3 ||
      poses.size() != static_cast<size_t>(frames) * pose_width || trans.size() != static_cast<size_t>(frames) * 3)
    throw Error(source_ + ": pose_frames called with mismatched array sizes");
  std::vector<float> joints(static_cast<size_t>(frames) * num_joints_ * 3);
  std::vector<double> frame(static_cast<size_t>(num_joints_) * 3);
  for (int64_t f = 0; f < frames; ++f) {
    pose_frame(rest.data(), poses.data() + f * pose_width, trans.data() + f * 3, frame.data());
    float* out = joints.data() + f * num_joints_ * 3;
    for (size_t i = 0; i < frame.size(); ++i) out[i] = static_cast<float>(frame[i]);
  }
  return joints;
}

}  // namespace kpe
