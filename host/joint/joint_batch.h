// One batch of a corpus's sequences through the joint space, as the
// commands reconstruct, interpolate and modify run it (host/joint/joint_run.h):
// each sequence conformed to KP form at 30 fps (its gaps filled, see
// engine/joint/gaps.h), its KP extracted on the CPU (the training data's
// extraction: kpe.extract's settings), the representation at 15 fps, the
// model, then world joints brought back to the sequence's own frames
// (engine/joint/frame_times.h) and, where frames were masked, joined to the
// known frames (join_seams).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/joint/joint_space.h"
#include "engine/joint/kp_edit.h"
#include "engine/motion/skeleton.h"
#include "host/hdf5/corpus_file.h"

namespace kpe {

// What the batch runs.
enum class JointTask { reconstruct_motion, reconstruct_kp, interpolate };

struct JointBatchInput {
  std::string path;  // of the corpus, for messages
  const CorpusData* corpus = nullptr;
  const Skeleton* skeleton = nullptr;
  int64_t first = 0, count = 0;               // sequences
  std::span<const uint8_t> masked;            // [corpus frames] (interpolate), 1: masked
  std::span<const joint::KpEdit> edits;       // modify: applied to the sequences they name
  std::span<const int64_t> edit_sequences;    // the sequence index of each edit
};

struct JointBatchOutput {
  std::vector<float> joints;       // motion: [source frames of the batch, 17, 3] in KP form
  std::vector<int8_t> kp;          // reconstruct_kp: [30 fps frames of the batch, 392]
  std::vector<int64_t> offsets{0}; // rows of each sequence (source frames, or 30 fps frames for kp)
};

// The format (rate, up axis, units) of sequence n of `corpus`.
SourceFormat sequence_format(const CorpusData& corpus, int64_t n);

JointBatchOutput run_joint_batch(joint::JointSpace& space, JointTask task, const JointBatchInput& in,
                                 ThreadPool& pool);

}  // namespace kpe
