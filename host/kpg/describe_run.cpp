#include "host/kpg/describe_run.h"

#include <algorithm>
#include <memory>

#include "engine/base/closest_names.h"
#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/kp/phrase_availability.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/file_info.h"
#include "host/hdf5/kp_file.h"
#include "host/kpg/describe_json.h"
#include "host/pipeline/batch_plan.h"

namespace kpe {
namespace {

// Sequences [first, first + count) to describe: the one named, or all.
struct Selection {
  int64_t first = 0, count = 0;
};

// "FILE: no sequence 'NAME'; did you mean 'A' or 'B'? (`kpe info --names
// FILE` lists its N names)".
std::string no_such_sequence(const std::string& input, const std::vector<std::string>& names,
                             const std::string& name) {
  const std::vector<std::string> near = closest_names(names, name);
  std::string message = input + ": no sequence " + shown_text(name);
  for (size_t k = 0; k < near.size(); ++k)
    message += (k == 0 ? "; did you mean " : k + 1 == near.size() ? " or " : ", ") + shown_text(near[k]);
  if (!near.empty()) message += "?";
  return message + " (`kpe info --names " + input + "` lists its " + std::to_string(names.size()) + " names)";
}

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

// The selected sequences, fed to the describers piece by piece as batches
// of at most `frame_budget` KP frames arrive (plan_split_batches over
// them): `read(first, range)` reads batch `range`, whose first sequence is
// the file's `first`, and returns its own rows (halos aside) of classes and,
// when the input has them, indicators. One sequence is in progress at a
// time, its runs (and timeline) carried from batch to batch.
class Describer {
 public:
  Describer(const DescribeRequest& request, const Catalog& catalog, const DescribeResult& header, double fps)
      : request_(request), catalog_(catalog), header_(header), fps_(fps) {}

  template <typename Read>
  void run(const std::vector<std::string>& names, const std::vector<int64_t>& kp_lengths, Selection s,
           int64_t frame_budget, const DescribedMotionSink& sink, Read&& read) {
    const std::span<const int64_t> lengths(kp_lengths.data() + s.first, static_cast<size_t>(s.count));
    for (SequenceRange range : plan_split_batches(lengths, frame_budget)) {
      const auto [kp, indicators] = read(range.first + s.first, range);
      for (const SequencePiece& p : sequence_pieces(range, lengths)) {
        if (p.first_frame == 0) start();
        const KpSequence piece{kp + p.row * kNumPhrases, p.frames};
        runs_->add(piece, indicators ? indicators + p.row * kNumPhrases : nullptr, p.first_frame);
        if (timeline_) timeline_->add(piece, p.first_frame);
        if (p.last) sink(header_, finish(names[s.first + p.sequence], lengths[p.sequence]));
      }
    }
  }

 private:
  void start() {
    runs_.emplace(catalog_, header_.available, request_.min_run, request_.max_runs);
    if (request_.timeline) timeline_.emplace(request_.max_runs);
  }
  DescribedMotion finish(const std::string& name, int64_t frames) {
    DescribedMotion m{name, runs_->finish(frames, fps_), {}};
    if (timeline_) m.timeline = timeline_->finish(frames);
    return m;
  }

  const DescribeRequest& request_;
  const Catalog& catalog_;
  const DescribeResult& header_;
  double fps_;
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
  Describer describer(r, Catalog::get(header.profile), header, reader.fps());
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
        return std::pair<const int8_t*, const float*>{kp.data(), with_indicators ? indicators.data() : nullptr};
      });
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
  Describer describer(r, catalog, header, kKpFps);
  describer.run(
      reader.names(), reader.kp_lengths(), s,
      frames_per_batch(static_cast<double>(memory), bytes_per_frame, reader.kp_lengths()), sink,
      [&](int64_t first, SequenceRange range) {
        range.first = first;
        reader.read_into(range, batch, pool);
        kp.resize(static_cast<size_t>(batch.frames()) * kNumPhrases);
        indicators.resize(kp.size());
        extractor->extract(view_of(batch), {kp.data(), indicators.data()});
        const size_t skip = static_cast<size_t>(range.halo_before()) * kNumPhrases;
        return std::pair<const int8_t*, const float*>{kp.data() + skip, indicators.data() + skip};
      });
}

}  // namespace

void describe_each(const DescribeRequest& request, const DescribedMotionSink& sink) {
  if (request.min_run < 1) throw Error("--min-run " + std::to_string(request.min_run) + ": must be at least 1");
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
