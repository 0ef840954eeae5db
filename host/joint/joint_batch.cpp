#include "host/joint/joint_batch.h"

#include <algorithm>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/joint/frame_times.h"
#include "engine/joint/gaps.h"
#include "engine/joint/masked_kp.h"
#include "engine/joint/motion_representation.h"
#include "engine/kp/extract_cpu.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/conform.h"

namespace kpe {
namespace {

constexpr int kJointWidth = 3 * kNumJoints;

// The batch in KP form at 30 fps (gaps filled) and each sequence's known frames there.
struct Conformed {
  std::vector<float> joints;
  std::vector<int64_t> offsets{0};
  std::vector<uint8_t> known;  // [frames]
};

std::vector<uint8_t> known_source_frames(const JointBatchInput& in, int64_t n) {
  const CorpusData& c = *in.corpus;
  const int64_t begin = c.offsets[n], frames = c.offsets[n + 1] - begin;
  std::vector<uint8_t> known(frames, 1);
  if (!in.masked.empty())
    for (int64_t i = 0; i < frames; ++i) known[i] = !in.masked[begin + i];
  return known;
}

std::vector<float> source_rows(const CorpusData& c, const Skeleton& skeleton, int64_t n, SourceFormat format) {
  const int64_t begin = c.offsets[n], frames = c.offsets[n + 1] - begin;
  return conform_sequence(skeleton, c.joints.data() + begin * c.num_joints * 3, frames, c.num_joints, format);
}

joint::PresentJoints present_joints(const Skeleton& s) {
  joint::PresentJoints present{};
  for (int j = 0; j < kNumJoints; ++j) present[j] = s.has(static_cast<Joint>(j));
  return present;
}

Conformed conform_batch(const JointBatchInput& in) {
  Conformed out;
  for (int64_t n = in.first; n < in.first + in.count; ++n) {
    const SourceFormat format = sequence_format(*in.corpus, n);
    std::vector<float> rows = source_rows(*in.corpus, *in.skeleton, n, format);
    const int64_t frames = static_cast<int64_t>(rows.size()) / kJointWidth;
    std::vector<uint8_t> known =
        joint::known_at_rate(known_source_frames(in, n), format.fps, frames, kKpFps);
    if (std::find(known.begin(), known.end(), 1) == known.end())
      throw InputError(in.path + ": sequence " + shown_text(in.corpus->names[n]) +
                       ": no frame at 30 fps has both source frames around it known");
    joint::fill_gaps(rows, known, kJointWidth);
    // Checked here so that a clip without a facing is named (motion_representation names batch indices).
    joint::canonicalisation_of(rows.data(), present_joints(*in.skeleton),
                               in.path + ": sequence " + shown_text(in.corpus->names[n]));
    out.joints.insert(out.joints.end(), rows.begin(), rows.end());
    out.known.insert(out.known.end(), known.begin(), known.end());
    out.offsets.push_back(out.offsets.back() + frames);
  }
  return out;
}

std::vector<int8_t> extract_kp(const Conformed& c, const Skeleton& skeleton, ThreadPool& pool) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  CpuExtractor extractor({Profile::paper, default_threshold(Profile::paper), phrase_availability(skeleton, catalog)},
                         pool);
  std::vector<int8_t> kp(c.offsets.back() * kNumPhrases);
  extractor.extract({c.joints.data(), c.offsets}, {kp.data(), nullptr});
  return kp;
}

// Rows of the even 30 fps frames, per sequence: the model's 15 fps frames.
template <class T>
std::vector<T> even_frames(std::span<const T> rows, std::span<const int64_t> offsets, int width) {
  std::vector<T> out;
  for (size_t s = 0; s + 1 < offsets.size(); ++s)
    for (int64_t i = offsets[s]; i < offsets[s + 1]; i += joint::kFrameStep)
      out.insert(out.end(), rows.begin() + i * width, rows.begin() + (i + 1) * width);
  return out;
}

// The KP the paper's procedure is given at 15 fps and which cells it keeps
// (engine/joint/masked_kp.h), with the batch's edits.
std::vector<uint8_t> prepare_kp(const JointBatchInput& in, const std::vector<int64_t>& offsets15,
                                std::span<const uint8_t> known15, std::vector<float>& kp) {
  std::vector<uint8_t> kept = joint::mask_kp(kp, known15);
  for (size_t e = 0; e < in.edits.size(); ++e) {
    const int64_t s = in.edit_sequences[e] - in.first;
    if (s < 0 || s >= in.count) continue;
    const double fps = sequence_format(*in.corpus, in.edit_sequences[e]).fps;
    const auto [first, end] = joint::edit_model_rows(in.edits[e], fps, offsets15[s + 1] - offsets15[s]);
    joint::apply_kp_edit(kp, kept, offsets15[s] + first, offsets15[s] + end, in.edits[e].column, in.edits[e].value);
  }
  return kept;
}

}  // namespace

SourceFormat sequence_format(const CorpusData& c, int64_t n) {
  return {c.sequence_fps.empty() ? c.fps : c.sequence_fps[n], up_axis_from_id(c.up_axis), metres_per_unit(c.units)};
}

JointBatchOutput run_joint_batch(joint::JointSpace& space, JointTask task, const JointBatchInput& in,
                                 ThreadPool& pool) {
  const Conformed conformed = conform_batch(in);
  const joint::PresentJoints present = present_joints(*in.skeleton);
  const std::string context = in.path;
  joint::Representation r = joint::motion_representation(conformed.joints, conformed.offsets, present, context);
  const std::vector<int64_t> lengths = joint::lengths_of(r.offsets);
  const std::vector<int8_t> kp30 = extract_kp(conformed, *in.skeleton, pool);
  const std::vector<int8_t> kp15_classes = even_frames<int8_t>(kp30, conformed.offsets, kNumPhrases);
  std::vector<float> kp15(kp15_classes.begin(), kp15_classes.end());
  JointBatchOutput out;

  if (task == JointTask::reconstruct_kp) {
    const std::vector<float> values =
        space.decode_kp(space.encode_kp(kp15, r.offsets), joint::Memory::kp, lengths);
    for (int64_t s = 0; s < in.count; ++s) {
      const int64_t frames30 = conformed.offsets[s + 1] - conformed.offsets[s];
      const std::vector<float> rows = joint::rows_at_rate(
          std::span<const float>(values).subspan(r.offsets[s] * kNumPhrases, lengths[s] * kNumPhrases), lengths[s],
          joint::kModelFps, kNumPhrases, frames30, kKpFps);
      const size_t at = out.kp.size();
      out.kp.resize(at + rows.size());
      decode::classify_outputs(rows, joint::kKpClassThreshold, out.kp.data() + at);
      out.offsets.push_back(out.offsets.back() + frames30);
    }
    return out;
  }

  std::vector<float> features;
  if (task == JointTask::reconstruct_motion) {
    features = space.decode_motion(space.encode_motion(r.features, r.offsets), joint::Memory::motion, lengths);
  } else {
    const std::vector<uint8_t> known15 = even_frames<uint8_t>(conformed.known, conformed.offsets, 1);
    const std::vector<uint8_t> kept = prepare_kp(in, r.offsets, known15, kp15);
    features = space.interpolate(r.features, kp15, kept, r.offsets);
  }
  const std::vector<float> joints15 =
      joint::joints_from_representation(features, r.offsets, r.canonicalisations, present, context);
  for (int64_t s = 0; s < in.count; ++s) {
    const int64_t n = in.first + s;
    const SourceFormat format = sequence_format(*in.corpus, n);
    const int64_t frames = in.corpus->offsets[n + 1] - in.corpus->offsets[n];
    std::vector<float> rows = joint::rows_at_rate(
        std::span<const float>(joints15).subspan(r.offsets[s] * kJointWidth, lengths[s] * kJointWidth), lengths[s],
        joint::kModelFps, kJointWidth, frames, format.fps);
    if (task == JointTask::interpolate) {
      // The known frames exactly as the input gives them in KP form (at its own rate: no resampling).
      SourceFormat same_rate = format;
      same_rate.fps = kKpFps;
      const std::vector<float> given = source_rows(*in.corpus, *in.skeleton, n, same_rate);
      joint::join_seams(rows, given, known_source_frames(in, n), kJointWidth);
    }
    out.joints.insert(out.joints.end(), rows.begin(), rows.end());
    out.offsets.push_back(out.offsets.back() + frames);
  }
  return out;
}

}  // namespace kpe
