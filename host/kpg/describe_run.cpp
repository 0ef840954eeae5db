#include "host/kpg/describe_run.h"

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/file_info.h"
#include "host/hdf5/kp_file.h"
#include "host/pipeline/batch_plan.h"

namespace kpe {
namespace {

// Sequences [first, first + count) to describe: the one named, or all.
struct Selection {
  int64_t first = 0, count = 0;
};

Selection selected(const std::string& path, const std::vector<std::string>& names, const std::string& name) {
  if (name.empty() && !names.empty()) return {0, static_cast<int64_t>(names.size())};
  const auto it = name.empty() ? names.end() : std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw InputError(path + ": no sequence " + shown_text(name));
  return {it - names.begin(), 1};
}

// The selected sequences, fed to the describers piece by piece as batches
// of at most `frame_budget` KP frames arrive (plan_split_batches over
// them): `read(first, range)` reads batch `range`, whose first sequence is
// the file's `first`, and returns its own rows (halos aside) of classes and,
// when the input has them, indicators. One sequence is in progress at a
// time, its runs (and timeline) carried from batch to batch.
class Describer {
 public:
  Describer(const DescribeRequest& request, const Catalog& catalog, const std::vector<uint8_t>& available,
            double fps, int64_t motions)
      : request_(request),
        catalog_(catalog),
        available_(available),
        fps_(fps),
        with_timeline_(request.timeline && motions == 1) {}

  template <typename Read>
  DescribeResult run(const std::vector<std::string>& names, const std::vector<int64_t>& kp_lengths, Selection s,
                     int64_t frame_budget, Read&& read) {
    DescribeResult result;
    const std::span<const int64_t> lengths(kp_lengths.data() + s.first, static_cast<size_t>(s.count));
    for (SequenceRange range : plan_split_batches(lengths, frame_budget)) {
      const auto [kp, indicators] = read(range.first + s.first, range);
      for (const SequencePiece& p : sequence_pieces(range, lengths)) {
        if (p.first_frame == 0) start();
        const KpSequence piece{kp + p.row * kNumPhrases, p.frames};
        runs_->add(piece, indicators ? indicators + p.row * kNumPhrases : nullptr, p.first_frame);
        if (timeline_) timeline_->add(piece, p.first_frame);
        if (p.last) result.motions.push_back(finish(names[s.first + p.sequence], lengths[p.sequence]));
      }
    }
    return result;
  }

 private:
  void start() {
    runs_.emplace(catalog_, available_, request_.min_run);
    if (with_timeline_) timeline_.emplace();
  }
  DescribedMotion finish(const std::string& name, int64_t frames) {
    DescribedMotion m{name, runs_->finish(frames, fps_), {}};
    if (timeline_) m.timeline = timeline_->finish(frames);
    return m;
  }

  const DescribeRequest& request_;
  const Catalog& catalog_;
  const std::vector<uint8_t>& available_;
  double fps_;
  bool with_timeline_;
  std::optional<PhraseRunCollector> runs_;      // of the sequence in progress
  std::optional<KpTimelineBuilder> timeline_;
};

DescribeResult describe_kp_file(const DescribeRequest& r) {
  const KpReader reader = KpReader::open(r.input);
  const Profile profile = profile_from_id(reader.header().profile);
  const std::vector<uint8_t>& available = reader.header().available;
  const Selection s = selected(r.input, reader.names(), r.name);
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
  Describer describer(r, Catalog::get(profile), available, reader.fps(), s.count);
  DescribeResult result = describer.run(
      reader.names(), lengths, s, frames_per_batch(static_cast<double>(memory), bytes_per_frame, lengths),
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
  result.profile = profile;
  result.available = available;
  return result;
}

DescribeResult describe_corpus(const DescribeRequest& r) {
  const CorpusReader reader = CorpusReader::open(r.input);
  const Catalog& catalog = Catalog::get(r.profile);
  const std::vector<uint8_t> available = phrase_availability(reader.skeleton(), catalog);
  ThreadPool pool(r.threads);
  const std::unique_ptr<Extractor> extractor =
      make_extractor(r.device, {r.profile, r.threshold.value_or(default_threshold(r.profile)), available}, pool);
  const Selection s = selected(r.input, reader.names(), r.name);
  // Per KP frame: its source frames, KP-form joints, classes and
  // indicators; the reader's chunk cache comes out of the budget first.
  const double bytes_per_frame = reader.read_bytes_per_kp_frame() + kNumPhrases * (1 + sizeof(float));
  const int64_t memory = batch_memory(r.memory_budget, reader.chunk_cache_bytes());
  MotionBatch batch;
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  Describer describer(r, catalog, available, kKpFps, s.count);
  DescribeResult result = describer.run(
      reader.names(), reader.kp_lengths(), s,
      frames_per_batch(static_cast<double>(memory), bytes_per_frame, reader.kp_lengths()),
      [&](int64_t first, SequenceRange range) {
        range.first = first;
        reader.read_into(range, batch, pool);
        kp.resize(static_cast<size_t>(batch.frames()) * kNumPhrases);
        indicators.resize(kp.size());
        extractor->extract(view_of(batch), {kp.data(), indicators.data()});
        const size_t skip = static_cast<size_t>(range.halo_before()) * kNumPhrases;
        return std::pair<const int8_t*, const float*>{kp.data() + skip, indicators.data() + skip};
      });
  result.profile = r.profile;
  result.available = available;
  return result;
}

std::vector<double> seconds_of(const FrameRange& r, double fps) {
  return {static_cast<double>(r.first) / fps, static_cast<double>(r.last + 1) / fps};
}

}  // namespace

DescribeResult run_describe(const DescribeRequest& request) {
  if (request.min_run < 1) throw Error("--min-run " + std::to_string(request.min_run) + ": must be at least 1");
  const std::string kind = describe_h5(request.input).value("kind", "");
  if (kind == "kp") return describe_kp_file(request);
  if (kind == "corpus") return describe_corpus(request);
  throw InputError(request.input + ": neither a KP file nor a motion corpus");
}
std::string describe_json(const DescribeResult& result) {
  const Catalog& catalog = Catalog::get(result.profile);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const DescribedMotion& m : result.motions) {
    const MotionDescription& d = m.description;
    nlohmann::ordered_json j;
    j["name"] = m.name;
    j["frames"] = d.frames;
    j["fps"] = d.fps;
    j["runs"] = nlohmann::ordered_json::array();
    for (const PhraseRun& r : d.runs)
      j["runs"].push_back({{"phrase", catalog[r.column].id()}, {"column", r.column}, {"sign", r.sign},
                           {"text", catalog[r.column].text(r.sign)}, {"frames", {r.frames.first, r.frames.last}},
                           {"seconds", seconds_of(r.frames, d.fps)}, {"magnitude", r.magnitude}});
    j["sentences"] = nlohmann::ordered_json::array();
    for (const DescriptionSpan& s : d.spans) {
      std::vector<std::string> phrases;
      for (const DescribedPhrase& p : s.phrases) phrases.push_back(p.text);
      j["sentences"].push_back({{"frames", {s.frames.first, s.frames.last}}, {"seconds", seconds_of(s.frames, d.fps)},
                                {"phrases", phrases}});
    }
    out.push_back(std::move(j));
  }
  return out.dump(2) + "\n";
}

}  // namespace kpe
