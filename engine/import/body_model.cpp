#include "engine/import/body_model.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "engine/base/checked_size.h"
#include "engine/base/error.h"
#include "engine/base/number_text.h"

namespace kpe {
namespace {

// The root's parent as stored: -1 in int arrays, 2^32 - 1 in uint32 ones.
constexpr double kRootParentUint32 = 4294967295.0;
// SMPL-X's joint count: the most any recognised model has.
constexpr int kMaxJoints = 55;

// Extent `axis` of an array as the int counts are held in.
int extent_as_int(const Array& a, size_t axis, const char* name, const std::string& source) {
  const std::optional<int> extent = checked_int(a.shape[axis]);
  if (!extent)
    throw InputError(source + ": array '" + name + "' has shape " + shape_text(a.shape) + ": extent " +
                     std::to_string(axis) + " is beyond what kpe indexes");
  return *extent;
}

BodyModelKind kind_from_joints(int joints, const std::string& source) {
  for (BodyModelKind k : {BodyModelKind::smpl, BodyModelKind::smplh, BodyModelKind::smplx})
    if (body_model_joints(k) == joints) return k;
  throw InputError(source + ": array 'J_regressor' has " + std::to_string(joints) +
                   " joints, not an SMPL (24), SMPL+H (52) or SMPL-X (55) model");
}

// Frames are posed kLanes at a time: every loop over lanes runs the same
// arithmetic on independent frames, so the compiler vectorises it.
constexpr int kLanes = 8;
using Lanes = double[kLanes];

// Above this, the two-part reduction by pi/2 loses digits: such lanes (and
// non-finite ones) take std::sin and std::cos instead.
constexpr double kReducedAngleLimit = 1e5;

// sin and cos per lane of t >= 0: reduction to r in [-pi/4, pi/4] by the
// nearest multiple q of pi/2 (pi/2 split in two, so q * kPio2Hi is exact),
// then fdlibm's minimax polynomials: within 3 ulp of libm and 4e-16
// absolute (measured on 6 million angles below 1e5). libm's sincos is a
// call per angle, which keeps the lane loop from vectorising.
void sincos_lanes(const Lanes& t, Lanes& s, Lanes& c) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  for (int i = 0; i < kLanes; ++i) {
    const double ti = t[i] < kReducedAngleLimit ? t[i] : 0.0;
    const int q = static_cast<int>(ti * kTwoOverPi + 0.5);
    const double qd = q;
    const double r = (ti - qd * kPio2Hi) - qd * kPio2Lo;
    const double z = r * r;
    const double sr = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    const double cr = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    const int n = q & 3;
    const double sa = (n & 1) ? cr : sr, ca = (n & 1) ? sr : cr;
    s[i] = (n & 2) ? -sa : sa;
    c[i] = ((n + 1) & 2) ? -ca : ca;
  }
  for (int i = 0; i < kLanes; ++i)
    if (!(t[i] < kReducedAngleLimit)) s[i] = std::sin(t[i]), c[i] = std::cos(t[i]);
}

// Rodrigues per lane: R = c I + s [u]x + (1 - c) u u^T with u = w / t; below
// t = 1e-8 the first-order I + [w]x (c = 1, s = 1 on the unnormalised w).
void rotations_lanes(const Lanes (&w)[3], Lanes (&R)[9]) {
  Lanes t, s, c;
  for (int i = 0; i < kLanes; ++i) t[i] = std::sqrt(w[0][i] * w[0][i] + w[1][i] * w[1][i] + w[2][i] * w[2][i]);
  sincos_lanes(t, s, c);
  for (int i = 0; i < kLanes; ++i) {
    const bool small = t[i] < 1e-8;
    const double inv = small ? 1.0 : 1.0 / t[i];
    const double si = small ? 1.0 : s[i], ci = small ? 1.0 : c[i], v = 1.0 - ci;
    const double x = w[0][i] * inv, y = w[1][i] * inv, z = w[2][i] * inv;
    const double vx = v * x, vy = v * y, vz = v * z;
    R[0][i] = ci + vx * x, R[1][i] = vx * y - si * z, R[2][i] = vx * z + si * y;
    R[3][i] = vx * y + si * z, R[4][i] = ci + vy * y, R[5][i] = vy * z - si * x;
    R[6][i] = vx * z - si * y, R[7][i] = vy * z + si * x, R[8][i] = ci + vz * z;
  }
}

// Up to kLanes frames: pose rows at poses + f * pose_width, translations at
// trans + f * 3, posed joints [J, 3] to out + f * J * 3. Unused lanes pose
// the rest pose and are not written.
template <typename Out>
void pose_block(const std::vector<int>& parents, const std::vector<uint8_t>& has_children,
                const double* rest, const double* poses, int pose_width, const double* trans, int count,
                Out* out) {
  const int J = static_cast<int>(parents.size());
  // G: global rotation of each joint; P: its translation, the posed joint.
  alignas(64) Lanes G[kMaxJoints][9];
  alignas(64) Lanes P[kMaxJoints][3];
  alignas(64) Lanes w[3];
  alignas(64) Lanes R[9];
  auto load_axis_angles = [&](int k) {
    for (int a = 0; a < 3; ++a)
      for (int f = 0; f < kLanes; ++f) w[a][f] = f < count ? poses[f * pose_width + k * 3 + a] : 0.0;
  };
  load_axis_angles(0);
  rotations_lanes(w, G[0]);
  for (int a = 0; a < 3; ++a)
    for (int f = 0; f < kLanes; ++f) P[0][a][f] = rest[a];
  for (int k = 1; k < J; ++k) {
    const int p = parents[k];
    const double d[3] = {rest[k * 3] - rest[p * 3], rest[k * 3 + 1] - rest[p * 3 + 1],
                         rest[k * 3 + 2] - rest[p * 3 + 2]};
    for (int a = 0; a < 3; ++a)
      for (int f = 0; f < kLanes; ++f)
        P[k][a][f] = P[p][a][f] + G[p][a * 3][f] * d[0] + G[p][a * 3 + 1][f] * d[1] + G[p][a * 3 + 2][f] * d[2];
    if (!has_children[k]) continue;
    load_axis_angles(k);
    rotations_lanes(w, R);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        for (int f = 0; f < kLanes; ++f)
          G[k][r * 3 + c][f] = G[p][r * 3][f] * R[c][f] + G[p][r * 3 + 1][f] * R[3 + c][f] +
                               G[p][r * 3 + 2][f] * R[6 + c][f];
  }
  for (int f = 0; f < count; ++f)
    for (int k = 0; k < J; ++k)
      for (int a = 0; a < 3; ++a) out[(f * J + k) * 3 + a] = static_cast<Out>(P[k][a][f] + trans[f * 3 + a]);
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
  Lanes axis_angle[3] = {};
  for (int a = 0; a < 3; ++a) axis_angle[a][0] = w[a];
  Lanes R[9];
  rotations_lanes(axis_angle, R);
  std::array<double, 9> out;
  for (int e = 0; e < 9; ++e) out[e] = R[e][0];
  return out;
}

BodyModel::BodyModel(const NamedArrays& arrays, std::string source) : source_(std::move(source)) {
  const Array& v_template = require_shape(arrays, "v_template", {-1, 3}, source_);
  // With no vertices the arrays sized by them hold nothing whatever their
  // other extents declare, and those extents size what this builds.
  if (v_template.shape[0] == 0) throw InputError(source_ + ": array 'v_template' has no vertices");
  num_vertices_ = extent_as_int(v_template, 0, "v_template", source_);
  const Array& shapedirs = require_shape(arrays, "shapedirs", {num_vertices_, 3, -1}, source_);
  num_directions_ = extent_as_int(shapedirs, 2, "shapedirs", source_);
  num_betas_ = num_directions_;
  const Array& regressor = require_array(arrays, "J_regressor", source_);
  if (regressor.shape.size() != 2)
    throw InputError(source_ + ": array 'J_regressor' has shape " + shape_text(regressor.shape) +
                     ", expected [J, V] (dense)");
  num_joints_ = extent_as_int(regressor, 0, "J_regressor", source_);
  kind_ = kind_from_joints(num_joints_, source_);
  if (kind_ == BodyModelKind::smplx) {
    // smplx's SMPLX: shapedirs holds the shape space (300 wide in the 2020
    // models, 10 in the older ones) and then the expression space (100, 10).
    const bool full = num_directions_ >= 400;
    expression_start_ = full ? 300 : 10;
    num_betas_ = std::min(num_directions_, expression_start_);
    num_expression_ = std::clamp(num_directions_ - expression_start_, 0, full ? 100 : 10);
  }
  if (regressor.shape[1] != num_vertices_)
    throw InputError(source_ + ": array 'J_regressor' has " + std::to_string(regressor.shape[1]) +
                     " columns, but 'v_template' has " + std::to_string(num_vertices_) + " vertices");
  const Array& kintree = require_shape(arrays, "kintree_table", {2, num_joints_}, source_);

  parents_.assign(num_joints_, -1);
  has_children_.assign(num_joints_, 0);
  const double root = kintree.data[0];
  if (root != -1.0 && root != kRootParentUint32)
    throw InputError(source_ + ": array 'kintree_table': joint 0 has parent " + number_text(root) +
                     ", expected -1 (the root)");
  for (int k = 0; k < num_joints_; ++k) {
    if (kintree.data[num_joints_ + k] != k)
      throw InputError(source_ + ": array 'kintree_table': row 1 column " + std::to_string(k) + " holds " +
                       number_text(kintree.data[num_joints_ + k]) + ", expected the joint index " +
                       std::to_string(k));
    if (k == 0) continue;
    const double p = kintree.data[k];
    if (!(p >= 0 && p < k && p == std::floor(p)))
      throw InputError(source_ + ": array 'kintree_table': joint " + std::to_string(k) + " has parent " +
                       number_text(p) + ", expected a joint before it");
    parents_[k] = static_cast<int>(p);
    has_children_[parents_[k]] = 1;
  }

  const int64_t B = num_directions_;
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

std::vector<double> BodyModel::rest_joints(std::span<const double> betas, std::span<const double> expression) const {
  const size_t shape = std::min(betas.size(), static_cast<size_t>(num_betas_));
  const size_t expressed = std::min(expression.size(), static_cast<size_t>(num_expression_));
  std::vector<double> joints = template_joints_;
  for (size_t i = 0; i < joints.size(); ++i) {
    const double* dirs = &joint_shapedirs_[i * num_directions_];
    for (size_t b = 0; b < shape; ++b) joints[i] += dirs[b] * betas[b];
    for (size_t e = 0; e < expressed; ++e) joints[i] += dirs[expression_start_ + e] * expression[e];
  }
  return joints;
}

void BodyModel::pose_frame(const double* rest, const double* pose, const double* trans, double* out) const {
  pose_block(parents_, has_children_, rest, pose, num_joints_ * 3, trans, 1, out);
}

void BodyModel::pose_frames_into(std::span<const double> rest, std::span<const double> poses,
                                 std::span<const double> trans, int64_t frames, int pose_width,
                                 float* out) const {
  if (pose_width != num_joints_ * 3)
    throw InputError(source_ + ": a pose of " + std::to_string(pose_width) + " values does not fit this " +
                     std::string(body_model_kind_id(kind_)) + " model's " + std::to_string(num_joints_) +
                     " joints (" + std::to_string(num_joints_ * 3) + " values)");
  if (rest.size() != static_cast<size_t>(num_joints_) * 3 ||
      poses.size() != static_cast<size_t>(frames) * pose_width || trans.size() != static_cast<size_t>(frames) * 3)
    throw Error(source_ + ": pose_frames called with mismatched array sizes");
  for (int64_t f = 0; f < frames; f += kLanes)
    pose_block(parents_, has_children_, rest.data(), poses.data() + f * pose_width, pose_width,
               trans.data() + f * 3, static_cast<int>(std::min<int64_t>(kLanes, frames - f)),
               out + f * num_joints_ * 3);
}

std::vector<float> BodyModel::pose_frames(std::span<const double> rest, std::span<const double> poses,
                                          std::span<const double> trans, int64_t frames,
                                          int pose_width) const {
  std::vector<float> joints(static_cast<size_t>(std::max<int64_t>(frames, 0)) * num_joints_ * 3);
  pose_frames_into(rest, poses, trans, frames, pose_width, joints.data());
  return joints;
}

}  // namespace kpe
