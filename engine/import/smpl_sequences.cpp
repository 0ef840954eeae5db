#include "engine/import/smpl_sequences.h"

#include <algorithm>
#include <span>

#include "engine/base/error.h"
#include "engine/base/number_text.h"

namespace kpe {
namespace {

// Copies `count` columns of a [T, width] array, from column `from`, into
// the pose rows at column `to`.
void copy_columns(const Array& src, int from, int count, SmplSequence& seq, int to) {
  const int64_t width = src.shape[1];
  const int pose_width = body_model_joints(seq.kind) * 3;
  for (int64_t f = 0; f < seq.frames; ++f)
    std::copy_n(&src.data[f * width + from], count, &seq.poses[f * pose_width + to]);
}

SmplSequence start(const std::string& source, SmplSequenceLayout layout, BodyModelKind kind, int64_t frames) {
  SmplSequence seq;
  seq.source = source;
  seq.layout = layout;
  seq.kind = kind;
  seq.frames = frames;
  seq.poses.assign(static_cast<size_t>(frames) * body_model_joints(kind) * 3, 0.0);
  return seq;
}

std::vector<double> betas_of(const NamedArrays& arrays, const std::string& source) {
  return require_shape(arrays, "betas", {-1}, source).data;
}

SmplSequence read_amass_smplh(const NamedArrays& arrays, const std::string& source) {
  const Array& poses = require_shape(arrays, "poses", {-1, 156}, source);
  const int64_t T = poses.shape[0];
  SmplSequence seq = start(source, SmplSequenceLayout::amass_smplh, BodyModelKind::smplh, T);
  seq.poses = poses.data;
  seq.trans = require_shape(arrays, "trans", {T, 3}, source).data;
  seq.betas = betas_of(arrays, source);
  seq.fps = require_scalar(arrays, "mocap_framerate", source);
  return seq;
}

// SMPL-X joints: 0 root, 1-21 body, 22 jaw, 23-24 eyes, 25-54 hands.
SmplSequence read_smplx_stageii(const NamedArrays& arrays, const std::string& source) {
  const Array& root = require_shape(arrays, "root_orient", {-1, 3}, source);
  const int64_t T = root.shape[0];
  SmplSequence seq = start(source, SmplSequenceLayout::smplx_stageii, BodyModelKind::smplx, T);
  copy_columns(root, 0, 3, seq, 0);
  copy_columns(require_shape(arrays, "pose_body", {T, 63}, source), 0, 63, seq, 3);
  copy_columns(require_shape(arrays, "pose_jaw", {T, 3}, source), 0, 3, seq, 66);
  if (arrays.contains("pose_eye")) copy_columns(require_shape(arrays, "pose_eye", {T, 6}, source), 0, 6, seq, 69);
  copy_columns(require_shape(arrays, "pose_hand", {T, 90}, source), 0, 90, seq, 75);
  seq.trans = require_shape(arrays, "trans", {T, 3}, source).data;
  seq.betas = betas_of(arrays, source);
  if (arrays.contains("expression")) {
    const Array& expression = require_shape(arrays, "expression", {T, -1}, source);
    // SMPL-X models have at most 100 expression directions; past them
    // coefficients are ignored, so a width beyond any model is a bad file.
    if (expression.shape[1] > 4096)
      throw InputError(source + ": array 'expression' has " + std::to_string(expression.shape[1]) +
                       " coefficients per frame (an SMPL-X model has at most 100)");
    seq.expression = expression.data;
    seq.expression_width = static_cast<int>(expression.shape[1]);
  }
  seq.fps = require_scalar(arrays, "mocap_frame_rate", source);
  return seq;
}

SmplSequence read_motionx_smplx322(const NamedArrays& arrays, const std::string& source) {
  const Array& m = require_shape(arrays, "smplx_322", {-1, 322}, source);
  const int64_t T = m.shape[0];
  if (T == 0) throw InputError(source + ": array 'smplx_322' has no frames");
  SmplSequence seq = start(source, SmplSequenceLayout::motionx_smplx322, BodyModelKind::smplx, T);
  copy_columns(m, 0, 66, seq, 0);     // root and body
  copy_columns(m, 156, 3, seq, 66);   // jaw; Motion-X has no eye poses
  copy_columns(m, 66, 90, seq, 75);   // hands
  seq.trans.resize(static_cast<size_t>(T) * 3);
  for (int64_t f = 0; f < T; ++f) std::copy_n(&m.data[f * 322 + 309], 3, &seq.trans[f * 3]);
  seq.expression_width = 50;
  seq.expression.resize(static_cast<size_t>(T) * 50);
  for (int64_t f = 0; f < T; ++f) std::copy_n(&m.data[f * 322 + 159], 50, &seq.expression[f * 50]);
  // One body per motion: the betas are stored on every frame.
  seq.betas.assign(m.data.begin() + 312, m.data.begin() + 322);
  for (int64_t f = 1; f < T; ++f)
    if (!std::equal(seq.betas.begin(), seq.betas.end(), m.data.begin() + f * 322 + 312)) {
      seq.notes.push_back(source + ": betas vary over frames (first at frame " + std::to_string(f) +
                          "); frame 0's are used");
      break;
    }
  seq.fps = 30.0;
  seq.up = UpAxis::y;
  return seq;
}

}  // namespace

std::string_view smpl_sequence_layout_id(SmplSequenceLayout layout) {
  switch (layout) {
    case SmplSequenceLayout::amass_smplh: return "amass-smplh";
    case SmplSequenceLayout::smplx_stageii: return "smplx-stageii";
    case SmplSequenceLayout::motionx_smplx322: return "motionx-smplx322";
  }
  return "";
}

SmplSequence read_smpl_sequence(const NamedArrays& arrays, const std::string& source) {
  SmplSequence seq;
  if (arrays.contains("smplx_322"))
    seq = read_motionx_smplx322(arrays, source);
  else if (arrays.contains("root_orient"))
    seq = read_smplx_stageii(arrays, source);
  else if (arrays.contains("poses"))
    seq = read_amass_smplh(arrays, source);
  else
    throw InputError(source + ": no SMPL-family parameters (none of 'smplx_322', 'root_orient', 'poses')");
  if (!(seq.fps > 0 && seq.fps < 1e6))
    throw InputError(source + ": frame rate " + number_text(seq.fps) + " is not a positive rate");
  return seq;
}

PosedSequence pose_smpl_sequence(const BodyModel& model, const SmplSequence& sequence) {
  if (model.kind() != sequence.kind)
    throw InputError(sequence.source + ": a " + std::string(smpl_sequence_layout_id(sequence.layout)) +
                     " sequence needs an " + std::string(body_model_kind_id(sequence.kind)) + " model, but " +
                     model.source() + " is an " + std::string(body_model_kind_id(model.kind())) + " model");
  PosedSequence out;
  out.frames = sequence.frames;
  out.num_joints = model.num_joints();
  out.fps = sequence.fps;
  out.up = sequence.up;
  out.skeleton = std::string(body_model_kind_id(model.kind()));
  out.notes = sequence.notes;
  if (sequence.betas.size() > static_cast<size_t>(model.num_shape_directions()))
    out.notes.push_back(sequence.source + ": " + std::to_string(sequence.betas.size()) + " betas, but " +
                        model.source() + " has " + std::to_string(model.num_shape_directions()) +
                        " shape directions: the rest are ignored");
  const int E = sequence.expression_width;
  const bool expressed = E > 0 && std::any_of(sequence.expression.begin(), sequence.expression.end(),
                                              [](double e) { return e != 0.0; });
  if (expressed && model.num_expression_directions() == 0)
    out.notes.push_back(sequence.source + ": an expression, but " + model.source() +
                        " has no expression directions: it is ignored");
  if (!expressed || model.num_expression_directions() == 0) {
    const std::vector<double> rest = model.rest_joints(sequence.betas);
    out.joints = model.pose_frames(rest, sequence.poses, sequence.trans, sequence.frames, model.num_joints() * 3);
    return out;
  }
  // The rest joints follow the expression: one per run of frames that share it.
  const int J3 = model.num_joints() * 3;
  out.joints.resize(static_cast<size_t>(sequence.frames) * J3);
  for (int64_t f = 0, g; f < sequence.frames; f = g) {
    const double* row = &sequence.expression[f * E];
    for (g = f + 1; g < sequence.frames && std::equal(row, row + E, &sequence.expression[g * E]); ++g) {
    }
    const std::vector<double> rest = model.rest_joints(sequence.betas, std::span<const double>(row, E));
    model.pose_frames_into(rest, std::span<const double>(&sequence.poses[f * J3], (g - f) * J3),
                           std::span<const double>(&sequence.trans[f * 3], (g - f) * 3), g - f, J3,
                           &out.joints[f * J3]);
  }
  return out;
}

}  // namespace kpe
