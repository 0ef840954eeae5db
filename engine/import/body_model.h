// SMPL-family body models (SMPL, SMPL+H, SMPL-X) reduced to what joint
// positions need: rest joints regressed from the shaped template, and
// forward kinematics along the kinematic tree with axis-angle poses. These
// are the joints the smplx package returns; pose blend shapes and skinning
// move vertices only, so they are left out.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/import/named_arrays.h"

namespace kpe {

// Recognised from the joint count J: smpl 24, smplh 52, smplx 55 (body,
// jaw and eyes in the first 25, then the hands).
enum class BodyModelKind { smpl, smplh, smplx };

std::string_view body_model_kind_id(BodyModelKind kind);  // "smpl", "smplh", "smplx"
int body_model_joints(BodyModelKind kind);                // 24, 52, 55

// Rotation matrix (row major) of an axis-angle vector w: with t = |w| and
// K the skew matrix of w / t, R = I + sin(t) K + (1 - cos t) K^2; below
// t = 1e-8 the first-order I + [w]x, exact to rounding there.
std::array<double, 9> rodrigues(const double* w);

class BodyModel {
 public:
  // From the arrays of a model file: v_template [V, 3], shapedirs [V, 3, B]
  // (for SMPL-X, shape then expression directions, split as smplx does: with
  // B >= 400, 300 shape and up to 100 expression from column 300; else 10
  // shape and up to 10 expression from column 10),
  // J_regressor [J, V] (dense), kintree_table [2, J] (row 0 the parents;
  // the root's is -1 or 4294967295, every other parent precedes its child).
  // `source` names the model file in errors.
  BodyModel(const NamedArrays& arrays, std::string source);

  const std::string& source() const { return source_; }
  BodyModelKind kind() const { return kind_; }
  int num_joints() const { return num_joints_; }
  int num_shape_directions() const { return num_betas_; }
  int num_expression_directions() const { return num_expression_; }  // 0 but for SMPL-X
  const std::vector<int>& parents() const { return parents_; }  // parents()[0] == -1

  // Rest joints [J, 3] = J_regressor @ (v_template + shape directions .
  // betas + expression directions . expression), smplx's shaped template.
  // Coefficients fewer than the directions are zero-padded, more truncated.
  std::vector<double> rest_joints(std::span<const double> betas, std::span<const double> expression = {}) const;

  // One frame: pose [J * 3] axis-angle per joint, trans [3]; writes the
  // posed joints [J, 3] to `out`.
  void pose_frame(const double* rest, const double* pose, const double* trans, double* out) const;

  // Frames of poses [T, J * 3] and translations [T, 3] -> joints [T, J, 3]
  // written to `out` (room for T * J * 3), eight frames at a time in
  // vector lanes. A pose width other than J * 3 throws an InputError naming
  // the model.
  void pose_frames_into(std::span<const double> rest, std::span<const double> poses,
                        std::span<const double> trans, int64_t frames, int pose_width, float* out) const;

  // The same, as a new array.
  std::vector<float> pose_frames(std::span<const double> rest, std::span<const double> poses,
                                 std::span<const double> trans, int64_t frames, int pose_width) const;

 private:
  std::string source_;
  BodyModelKind kind_ = BodyModelKind::smpl;
  int num_vertices_ = 0, num_joints_ = 0, num_betas_ = 0;
  int num_directions_ = 0, expression_start_ = 0, num_expression_ = 0;  // of shapedirs' B columns
  std::vector<int> parents_;
  // A joint's own rotation moves only its descendants: leaves skip it.
  std::vector<uint8_t> has_children_;
  // Regressed once at load: J_regressor @ v_template [J, 3] and
  // J_regressor @ shapedirs [J, 3, B], so rest joints cost J * 3 * B.
  std::vector<double> template_joints_;
  std::vector<double> joint_shapedirs_;
};

}  // namespace kpe
