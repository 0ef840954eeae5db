#include "host/find/find_input.h"

#include <memory>

#include "engine/kp/phrase_availability.h"
#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/kpg/amplitude_criterion.h"
#include "engine/motion/motion.h"
#include "engine/motion/skeleton.h"
#include "host/extract/extractor_factory.h"
#include "host/extract/sequence_height.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/file_info.h"
#include "host/hdf5/kp_file.h"
#include "host/pipeline/batch_plan.h"

namespace kpe {

struct FindInput::Readers {
  std::optional<KpReader> kp;
  std::optional<CorpusReader> corpus;
};

FindInput::FindInput(FindInputOptions options) : options_(std::move(options)), readers_(std::make_unique<Readers>()) {
  const std::string kind = describe_h5(options_.input).value("kind", "");
  FindInputHeader& h = header_;
  if (kind == "kp") {
    const KpReader& r = readers_->kp.emplace(KpReader::open(options_.input));
    h.profile = profile_from_id(r.header().profile);
    h.threshold = r.header().threshold;
    h.fps = r.fps();
    h.with_indicators = r.header().with_indicators;
    h.names = r.names();
    const std::vector<int64_t>& offsets = r.offsets();
    for (size_t n = 0; n + 1 < offsets.size(); ++n) h.lengths.push_back(offsets[n + 1] - offsets[n]);
  } else if (kind == "corpus") {
    const CorpusReader& r = readers_->corpus.emplace(CorpusReader::open(options_.input));
    h.corpus = true;
    h.profile = options_.profile;
    h.threshold = options_.threshold.value_or(default_threshold(options_.profile));
    h.fps = kKpFps;
    h.with_indicators = true;
    h.names = r.names();
    h.lengths = r.kp_lengths();
  } else {
    throw InputError(options_.input + ": neither a KP file nor a motion corpus");
  }
}

FindInput::~FindInput() = default;
FindInput::FindInput(FindInput&&) noexcept = default;

// A sequence's standing height from its first kHeightFrames frames, read
// again when its first piece is shorter (a long sequence starts in what is
// left of a batch), so that it does not depend on the batches.
double FindInput::corpus_height(int64_t n, const SequencePiece& first, const float* joints) const {
  return sequence_height(*readers_->corpus, n, joints, first.frames);
}

void FindInput::read(const std::function<void(const FindPiece&)>& piece) const {
  const FindInputHeader& h = header_;
  std::vector<int8_t> kp;
  std::vector<float> indicators;
  // The batch's rows (halos aside) and, for a corpus, its KP-form joints.
  const auto pieces = [&](const SequenceRange& range, const int8_t* rows, const float* ind, const float* joints,
                          std::vector<double>& heights) {
    for (const SequencePiece& p : sequence_pieces(range, h.lengths)) {
      const int64_t n = p.sequence;
      if (p.first_frame == 0) heights[n] = joints ? corpus_height(n, p, joints + p.row * kNumJoints * 3) : kReferenceHeight;
      piece({n, p.first_frame, p.frames, p.last, rows + p.row * kNumPhrases,
             ind ? ind + p.row * kNumPhrases : nullptr, heights[n]});
    }
  };
  std::vector<double> heights(h.names.size(), kReferenceHeight);
  if (readers_->kp) {
    const KpReader& reader = *readers_->kp;
    const int64_t bytes_per_frame = kNumPhrases * (1 + (h.with_indicators ? sizeof(float) : 0));
    const int64_t memory = batch_memory(options_.memory_budget, reader.chunk_cache_bytes());
    const int64_t budget = frames_per_batch(static_cast<double>(memory), bytes_per_frame, h.lengths);
    for (const SequenceRange& range : plan_split_batches(h.lengths, budget)) {
      const int64_t row = reader.offsets()[range.first] + range.begin;
      // One batch held at a time (see describe_run.cpp).
      kp = std::vector<int8_t>();
      kp = reader.read_kp(row, range.frames);
      if (h.with_indicators) {
        indicators = std::vector<float>();
        indicators = reader.read_indicators(row, range.frames);
      }
      pieces(range, kp.data(), h.with_indicators ? indicators.data() : nullptr, nullptr, heights);
    }
    return;
  }
  const CorpusReader& reader = *readers_->corpus;
  ThreadPool pool(options_.threads);
  const Catalog& catalog = Catalog::get(h.profile);
  const std::unique_ptr<Extractor> extractor = make_extractor(
      options_.device, {h.profile, h.threshold, phrase_availability(reader.skeleton(), catalog)}, pool);
  const double bytes_per_frame = reader.read_bytes_per_kp_frame() + kNumPhrases * (1 + sizeof(float));
  const int64_t memory = batch_memory(options_.memory_budget, reader.chunk_cache_bytes());
  const int64_t budget = frames_per_batch(static_cast<double>(memory), bytes_per_frame, h.lengths);
  MotionBatch batch;
  for (const SequenceRange& range : plan_split_batches(h.lengths, budget)) {
    reader.read_into(range, batch, pool);
    kp.resize(static_cast<size_t>(batch.frames()) * kNumPhrases);
    indicators.resize(kp.size());
    extractor->extract(view_of(batch), {kp.data(), indicators.data()});
    const int64_t skip = range.halo_before();
    pieces(range, kp.data() + skip * kNumPhrases, indicators.data() + skip * kNumPhrases,
           batch.joints.data() + skip * kNumJoints * 3, heights);
  }
}

}  // namespace kpe
