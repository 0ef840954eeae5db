#include "host/joint/joint_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/base/thread_pool.h"
#include "engine/joint/frame_mask.h"
#include "engine/joint/kp_edit.h"
#include "engine/joint/motion_representation.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/conform.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/kp_file.h"
#include "host/hdf5/same_file.h"
#include "host/hdf5/sequence_names.h"
#include "host/joint/joint_batch.h"
#include "host/joint/joint_space_file.h"
#include "host/joint/mask_file.h"
#include "host/joint/network_factory.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

using Clock = std::chrono::steady_clock;

const char* command_name(JointCommand c) {
  return c == JointCommand::reconstruct ? "reconstruct" : c == JointCommand::interpolate ? "interpolate" : "modify";
}

// Every sequence fits the encoders' positional tables at 15 fps.
void check_lengths(const CorpusData& c, const joint::JointSpaceModel& m, const std::string& path) {
  const int64_t limit = std::min(encode::max_frames(m.motion_encoder.config), encode::max_frames(m.kp_encoder.config));
  for (size_t n = 0; n + 1 < c.offsets.size(); ++n) {
    const int64_t frames = joint::model_frames(resampled_length(c.offsets[n + 1] - c.offsets[n],
                                                                sequence_format(c, n).fps));
    if (frames > limit)
      throw InputError(path + ": sequence " + shown_text(c.names[n]) + " has " + std::to_string(frames) +
                       " frames at 15 fps, more than the model's encoders take (" + std::to_string(limit) + ")");
  }
}

struct Edits {
  std::vector<joint::KpEdit> edits;
  std::vector<int64_t> sequences;
  std::vector<uint8_t> masked;
};

Edits parse_edits(const JointRequest& r, const CorpusData& c, const joint::JointSpaceModel& m) {
  if (r.edits.empty()) throw Error("kpe modify needs at least one --edit \"SEQUENCE PHRASE SIGN FIRST LAST\"");
  const Catalog& catalog = Catalog::get(profile_from_id(m.kp_profile));
  Edits out;
  out.masked.assign(c.offsets.back(), 0);
  for (const std::string& text : r.edits) {
    joint::KpEdit e = joint::parse_kp_edit(text, catalog);
    const auto it = std::find(c.names.begin(), c.names.end(), e.sequence);
    if (it == c.names.end())
      throw InputError("--edit " + shown_text(text) + ": " + r.corpus + " has no sequence " + shown_text(e.sequence));
    const int64_t n = it - c.names.begin();
    const int64_t frames = c.offsets[n + 1] - c.offsets[n];
    if (e.last >= frames)
      throw InputError("--edit " + shown_text(text) + ": frames " + std::to_string(e.first) + ".." +
                       std::to_string(e.last) + " are outside sequence " + shown_text(e.sequence) + " of " +
                       r.corpus + " (frames 0.." + std::to_string(frames - 1) + ")");
    const double fps = sequence_format(c, n).fps;
    const auto [first, end] = joint::edit_model_rows(e, fps, joint::model_frames(resampled_length(frames, fps)));
    if (first == end)
      throw InputError("--edit " + shown_text(text) + ": frames " + std::to_string(e.first) + ".." +
                       std::to_string(e.last) + " hold no frame of the model's 15 fps (a longer span)");
    std::fill(out.masked.begin() + c.offsets[n] + e.first, out.masked.begin() + c.offsets[n] + e.last + 1, 1);
    out.edits.push_back(std::move(e));
    out.sequences.push_back(n);
  }
  check_some_frame_known(out.masked, c.offsets, c.names, r.corpus + " (the --edit spans)");
  return out;
}

KpFileHeader kp_header(const JointRequest& r, const CorpusData& c, const std::string& device) {
  const Catalog& catalog = Catalog::get(Profile::paper);
  KpFileHeader h;
  for (const Phrase& p : catalog.phrases()) h.phrases.push_back(p.id());
  h.available = phrase_availability(skeleton_by_name(c.skeleton), catalog);
  h.threshold = default_threshold(Profile::paper);
  h.profile = "paper";
  h.device = device;
  h.engine_version = KPE_VERSION;
  h.skeleton = c.skeleton;
  h.source = r.corpus;
  return h;
}

}  // namespace

JointSummary run_joint(const JointRequest& r) {
  const auto t0 = Clock::now();
  check_output_is_not_input(r.output, std::array{r.corpus, r.model, r.mask_file});
  if (r.batch < 1) throw Error("--batch " + std::to_string(r.batch) + " is not a positive number of sequences");
  const joint::JointSpaceModel model = read_joint_space(r.model);
  const CorpusData corpus = read_corpus(r.corpus);
  if (corpus.skeleton != model.skeleton)
    throw InputError(r.corpus + ": skeleton " + shown_text(corpus.skeleton) + ", but the model " + r.model +
                     " was trained on " + shown_text(model.skeleton) + " (its root attribute skeleton)");
  check_sequence_names(r.corpus + ": dataset '/names'", corpus.names);
  check_lengths(corpus, model, r.corpus);
  const Skeleton& skeleton = skeleton_by_name(corpus.skeleton);

  Edits edits;
  std::vector<uint8_t> masked;
  if (r.command == JointCommand::interpolate) {
    if (r.mask_ratio.has_value() == !r.mask_file.empty())
      throw Error("kpe interpolate needs one of --mask-ratio R (with --seed S) and --mask FILE");
    if (r.mask_ratio) {
      masked = joint::random_frame_mask(corpus.offsets, *r.mask_ratio, r.seed);
    } else {
      masked = read_mask_file(r.mask_file, corpus.offsets, corpus.names, r.corpus);
    }
  } else if (r.command == JointCommand::modify) {
    edits = parse_edits(r, corpus, model);
    masked = edits.masked;
  }
  const JointTask task = r.command == JointCommand::reconstruct
                             ? (r.kp ? JointTask::reconstruct_kp : JointTask::reconstruct_motion)
                             : JointTask::interpolate;

  // Declared before every user, so it goes last.
  ThreadPool pool(r.threads);
  joint::JointSpace space(model, network_factory(r.device, pool));
  JointSummary summary;
  summary.device = space.device_name();
  summary.sequences = static_cast<int64_t>(corpus.names.size());
  std::unique_ptr<KpWriter> kp_writer;
  std::unique_ptr<CorpusWriter> writer;
  if (task == JointTask::reconstruct_kp) {
    kp_writer = std::make_unique<KpWriter>(r.output, kp_header(r, corpus, summary.device), r.force, pool);
  } else {
    writer = std::make_unique<CorpusWriter>(
        r.output, CorpusHeader{"kp17", kNumJoints, corpus.fps, "z", "m"}, r.force,
        CorpusLayout{.total_frames = corpus.offsets.back()});
  }
  Progress progress(command_name(r.command), summary.sequences, r.quiet, "sequences");
  for (int64_t first = 0; first < summary.sequences; first += r.batch) {
    JointBatchInput in{r.corpus, &corpus, &skeleton, first, std::min(r.batch, summary.sequences - first), masked,
                       edits.edits, edits.sequences};
    const JointBatchOutput out = run_joint_batch(space, task, in, pool);
    const std::span<const std::string> names(corpus.names.data() + first, in.count);
    if (kp_writer) {
      kp_writer->append(out.kp.data(), nullptr, out.offsets.back(), out.offsets, names);
    } else {
      for (int64_t s = 0; s < in.count; ++s) {
        const int64_t n = first + s;
        const std::span<const float> joints(out.joints.data() + out.offsets[s] * 3 * kNumJoints,
                                            (out.offsets[s + 1] - out.offsets[s]) * 3 * kNumJoints);
        writer->append(corpus.names[n], joints,
                       corpus.sequence_fps.empty() ? std::nullopt : std::optional<double>(corpus.sequence_fps[n]),
                       corpus.texts.empty() ? std::nullopt : std::optional<std::string>(corpus.texts[n]));
      }
    }
    summary.frames += out.offsets.back();
    ++summary.batches;
    progress.advance(in.count);
  }
  if (kp_writer) kp_writer->commit();
  if (writer) writer->commit();
  progress.finish();
  summary.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return summary;
}

}  // namespace kpe
