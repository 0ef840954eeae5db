// SMPL-family parameter sequences (per-frame axis-angle poses, translations,
// shape) in the layouts motion corpora ship them, and their joints through a
// body model:
//   amass-smplh       AMASS *_poses.npz: poses [T, 156] (52 joints x 3),
//                     trans [T, 3], betas [B], mocap_framerate; z up
//   smplx-stageii     AMASS SMPL-X *_stageii.npz: root_orient [T, 3],
//                     pose_body [T, 63], pose_hand [T, 90], pose_jaw [T, 3],
//                     optional pose_eye [T, 6], optional expression [T, E],
//                     trans, betas, mocap_frame_rate; z up
//   motionx-smplx322  Motion-X smplx_322 [T, 322]: root_orient 0:3,
//                     pose_body 3:66, pose_hand 66:156, jaw 156:159,
//                     face_expr 159:209 (the expression), face_shape
//                     209:309 (read by no smplx model: unused), trans
//                     309:312, betas 312:322; 30 fps, y up
// An SMPL-X expression enters the shaped template as the betas do, so it
// moves the joints regressed from the face (jaw, eyes, head) as in smplx.
// The `gender` string of a file is not read here: choosing the model file
// for it is the caller's job.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/import/body_model.h"
#include "engine/import/named_arrays.h"
#include "engine/motion/conform.h"

namespace kpe {

enum class SmplSequenceLayout { amass_smplh, smplx_stageii, motionx_smplx322 };

std::string_view smpl_sequence_layout_id(SmplSequenceLayout layout);

// One motion's parameters in its model's joint order.
struct SmplSequence {
  std::string source;                // the file, for errors
  SmplSequenceLayout layout = SmplSequenceLayout::amass_smplh;
  BodyModelKind kind = BodyModelKind::smplh;  // the model it needs
  int64_t frames = 0;
  std::vector<double> poses;         // [T, J * 3]; joints the file lacks (eyes) are 0
  std::vector<double> trans;         // [T, 3]
  std::vector<double> betas;         // as stored (the first frame's for Motion-X)
  std::vector<double> expression;    // [T, expression_width]; empty when none
  int expression_width = 0;
  double fps = 30.0;
  UpAxis up = UpAxis::z;
  std::vector<std::string> notes;    // what was read differently from what is stored
};

// Recognises the layout from the array names (smplx_322, then root_orient,
// then poses); an InputError naming `source` when none fits or a shape is off.
SmplSequence read_smpl_sequence(const NamedArrays& arrays, const std::string& source);

// Joints of a sequence, source rate and axes: what conformance takes.
struct PosedSequence {
  std::vector<float> joints;         // [T, J, 3] float32, metres
  int64_t frames = 0;
  int num_joints = 0;
  double fps = 30.0;
  UpAxis up = UpAxis::z;
  std::string skeleton;              // smpl, smplh or smplx: a name skeleton_by_name knows
  std::vector<std::string> notes;    // the sequence's, plus betas truncated to the model
};

// A model of another kind than the sequence needs is an InputError naming
// both files.
PosedSequence pose_smpl_sequence(const BodyModel& model, const SmplSequence& sequence);

}  // namespace kpe
