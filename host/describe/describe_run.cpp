#include "host/describe/describe_run.h"

#include <algorithm>
#include <memory>

#include "engine/base/closest_names.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/kp/phrase_availability.h"
#include "host/extract/extractor_factory.h"
#include "host/extract/sequence_height.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/file_info.h"
#include "host/hdf5/kp_file.h"
#include "host/describe/describe_json.h"
#include "host/pipeline/batch_plan.h"

namespace kpe {
namespace {

// Sequences [first, first + count) to describe: the one named, or all.
struct Selection {
  int64_t first = 0, count = 0;
};

Selection selected(const DescribeRequest& r, const std::vector<std::string>& names) {
  const std::string& name = r.name;
  Selection s;
  if (name.empty() && !names.empty()) {
    s = {0, static_cast<int64_t>(names.size())};
  } else {
    const auto it = name.empty() ? names.end() : std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InputError(no_such_sequence(r.input, names, name));
    s = {it - names.begin(), 1};
  }
  if (r.timeline && s.count != 1)
    throw Error(r.input + ": --svg draws one sequence and the file has " + std::to_string(s.count) +
                " (choose one with --name)");
  return s;
}

// A batch's own rows (halos aside): classes, and when the input has them,
// indicators and KP-form joints ([frames, 17, 3]: a corpus's).
struct BatchRows {
  const int8_t* kp = nullptr;
  const float* indicators = nullptr;
  const float* joints = nullptr;
};

// The rate of each sequence and its frames in that rate, where the
// description's frames are reported: a corpus's own, or none (the KP rate).
struct SourceRates {
  std::function<double(int64_t)> fps;      // of the file's sequence n
  std::function<int64_t(int64_t)> frames;  // of the file's sequence n
  // The standing height of the file's sequence n from its first piece's
  // joints and frames (sequence_height.h).
  std::function<double(int64_t, const float*, int64_t)> height;
};

// The selected sequences, fed to the describers piece by piece as batches
// of at most `frame_budget` KP frames arrive (plan_split_batches over
// them): `read(first, range)` reads batch `range`, whose first sequence is
// the file's `first`, and returns its BatchRows. One sequence is in progress
// at a time, its runs (and timeline) carried from batch to batch; its
// standing height is measured from its first piece's joints (the reference
// height without them).
class Describer {
 public:
  Describer(const DescribeRequest& request, const Catalog& catalog, const DescribeResult& header, double fps,
            CriterionSettings criterion, double threshold, SourceRates rates = {})
      : request_(request),
        catalog_(catalog),
        header_(header),
        fps_(fps),
        criterion_(criterion),
        threshold_(threshold),
        rates_(std::move(rates)) {}

  template <typename Read>
  void run(const std::vector<std::string>& names, const std::vector<int64_t>& kp_lengths, Selection s,
           int64_t frame_budget, const DescribedMotionSink& sink, Read&& read) {
    const std::span<const int64_t> lengths(kp_lengths.data() + s.first, static_cast<size_t>(s.count));
    for (SequenceRange range : plan_split_batches(lengths, frame_budget)) {
      const BatchRows rows = read(range.first + s.first, range);
      for (const SequencePiece& p : sequence_pieces(range, lengths)) {
        if (p.first_frame == 0)
          start(rows.joints && rates_.height
                    ? rates_.height(s.first + p.sequence, rows.joints + p.row * kNumJoints * 3, p.frames)
                    : kReferenceHeight);
        const KpSequence piece{rows.kp + p.row * kNumPhrases, p.frames};
        runs_->add(piece, rows.indicators ? rows.indicators + p.row * kNumPhrases : nullptr, p.first_frame);
        if (timeline_) timeline_->add(piece, p.first_frame);
        if (p.last) sink(header_, finish(s.first + p.sequence, names[s.first + p.sequence], lengths[p.sequence]));
      }
    }
  }

 private:
  void start(double height) {
    runs_.emplace(catalog_, header_.available, criterion_, height, threshold_, request_.max_runs);
    if (request_.timeline) timeline_.emplace(request_.max_runs);
  }
  DescribedMotion finish(int64_t sequence, const std::string& name, int64_t frames) {
    DescribedMotion m{name, runs_->finish(frames, fps_), {}, fps_};
    if (rates_.fps) to_source_rate(m.description, fps_, rates_.fps(sequence), rates_.frames(sequence));
    if (timeline_) m.timeline = timeline_->finish(frames);
    return m;
  }

  const DescribeRequest& request_;
  const Catalog& catalog_;
  const DescribeResult& header_;
  double fps_;
  CriterionSettings criterion_;
  double threshold_;
  SourceRates rates_;
  std::optional<PhraseRunCollector> runs_;      // of the sequence in progress
  std::optional<KpTimelineBuilder> timeline_;
};

void describe_kp_file(const DescribeRequest& r, const DescribedMotionSink& sink) {
  const KpReader reader = KpReader::open(r.input);
  DescribeResult header;
  header.profile = profile_from_id(reader.header().profile);
  header.available = reader.header().available;
  const Selection s = selected(r, reader.names());
  const std::vector<int64_t>& offsets = reader.offsets();
  std::vector<int64_t> lengths(offsets.size() - 1);
  for (size_t n = 0; n < lengths.size(); ++n) lengths[n] = offsets[n + 1] - offsets[n];
  const bool with_indicators = reader.header().with_indicators;
  // Per frame: its classes and indicators; the reader's chunk caches come
  // out of the budget first.
  const int64_t bytes_per_frame = kNumPhrases * (1 + (with_indicators ? sizeof(float) : 0));
  const int64_t memory = batch_memory(r.memory_budget, reader.chunk_cache_bytes());
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  CriterionSettings criterion = r.criterion;
  const bool fell_back = criterion.criterion != Criterion::sign && !with_indicators;
  if (fell_back) criterion.criterion = Criterion::sign;
  Describer describer(r, Catalog::get(header.profile), header, reader.fps(), criterion, reader.header().threshold);
  describer.run(
      reader.names(), lengths, s, frames_per_batch(static_cast<double>(memory), bytes_per_frame, lengths), sink,
      [&](int64_t first, const SequenceRange& range) {
        const int64_t row = offsets[first] + range.begin;
        // Each batch's storage goes before the next is read, so that one
        // batch is held at a time: assigned an empty vector (`kp = {}` assigns
        // an empty list, which keeps the storage).
        kp = std::vector<int8_t>();
        kp = reader.read_kp(row, range.frames);
        if (with_indicators) {
          indicators = std::vector<float>();
          indicators = reader.read_indicators(row, range.frames);
        }
        return BatchRows{kp.data(), with_indicators ? indicators.data() : nullptr, nullptr};
      });
  // Once all went well: a file that fails is one error line, not a note and
  // the error.
  if (fell_back && r.note)
    r.note(r.input + " has no /indicators: described under --criterion sign (extract with --indicators for "
                     "amplitudes)");
}

void describe_corpus(const DescribeRequest& r, const DescribedMotionSink& sink) {
  const CorpusReader reader = CorpusReader::open(r.input);
  const Catalog& catalog = Catalog::get(r.profile);
  DescribeResult header;
  header.profile = r.profile;
  header.available = phrase_availability(reader.skeleton(), catalog);
  const Selection s = selected(r, reader.names());
  ThreadPool pool(r.threads);
  const std::unique_ptr<Extractor> extractor = make_extractor(
      r.device, {r.profile, r.threshold.value_or(default_threshold(r.profile)), header.available}, pool);
  // Per KP frame: its source frames, KP-form joints, classes and
  // indicators; the reader's chunk cache comes out of the budget first.
  const double bytes_per_frame = reader.read_bytes_per_kp_frame() + kNumPhrases * (1 + sizeof(float));
  const int64_t memory = batch_memory(r.memory_budget, reader.chunk_cache_bytes());
  MotionBatch batch;
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  const double threshold = r.threshold.value_or(default_threshold(r.profile));
  const std::vector<int64_t>& source = reader.source_offsets();
  Describer describer(r, catalog, header, kKpFps, r.criterion, threshold,
                      {[&](int64_t n) { return reader.sequence_format(n).fps; },
                       [&](int64_t n) { return source[n + 1] - source[n]; },
                       [&](int64_t n, const float* joints, int64_t frames) {
                         return sequence_height(reader, n, joints, frames);
                       }});
  describer.run(
      reader.names(), reader.kp_lengths(), s,
      frames_per_batch(static_cast<double>(memory), bytes_per_frame, reader.kp_lengths()), sink,
      [&](int64_t first, SequenceRange range) {
        range.first = first;
        reader.read_into(range, batch, pool);
        kp.resize(static_cast<size_t>(batch.frames()) * kNumPhrases);
        indicators.resize(kp.size());
        extractor->extract(view_of(batch), {kp.data(), indicators.data()});
        const size_t skip = static_cast<size_t>(range.halo_before());
        return BatchRows{kp.data() + skip * kNumPhrases, indicators.data() + skip * kNumPhrases,
                         batch.joints.data() + skip * kNumJoints * 3};
      });
}

}  // namespace

void describe_each(const DescribeRequest& request, const DescribedMotionSink& sink) {
  if (request.criterion.min_run < 1)
    throw Error("--min-run " + std::to_string(request.criterion.min_run) + ": must be at least 1");
  const std::string kind = describe_h5(request.input).value("kind", "");
  if (kind == "kp") return describe_kp_file(request, sink);
  if (kind == "corpus") return describe_corpus(request, sink);
  throw InputError(request.input + ": neither a KP file nor a motion corpus");
}

DescribeResult run_describe(const DescribeRequest& request) {
  DescribeResult result;
  describe_each(request, [&](const DescribeResult& header, DescribedMotion&& motion) {
    result.profile = header.profile;
    result.available = header.available;
    result.motions.push_back(std::move(motion));
  });
  return result;
}

std::string describe_json(const DescribeResult& result) {
  std::string text;
  DescribeJsonWriter writer([&](std::string_view piece) { text += piece; });
  for (const DescribedMotion& m : result.motions) writer.add(Catalog::get(result.profile), m);
  writer.finish();
  return text;
}

}  // namespace kpe
