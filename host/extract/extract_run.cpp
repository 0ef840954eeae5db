#include "host/extract/extract_run.h"

#include <array>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/skeleton.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_file.h"
#include "host/hdf5/same_file.h"
#include "host/hdf5/sequence_names.h"
#include "host/pipeline/batch_plan.h"
#include "host/pipeline/bounded_queue.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct ExtractedBatch {
  SequenceRange range;
  MotionBatch motion;  // with the halo frames of its splits
  std::vector<int8_t> kp;
  std::vector<float> indicators;
};

// Batches in memory at once: one being read, one queued, one computing, one
// queued for the writer and one being written. They circulate: the writer
// hands each one back to the reader, whose next read reuses its storage.
constexpr int64_t kBatchesInFlight = 5;

// KP frames per batch. The reader's chunk cache comes out of the budget
// first (batch_memory); sequences longer than a batch are split (plan_split_batches), so
// this bounds the memory of any corpus. The batches' storage is reserved up
// front, so a batch is no larger than the corpus (frames_per_batch).
int64_t frame_budget(const ExtractRequest& request, const CorpusReader& reader) {
  const double bytes_per_frame =
      reader.read_bytes_per_kp_frame() + kNumPhrases + (request.indicators ? kNumPhrases * sizeof(float) : 0);
  const int64_t memory = batch_memory(request.memory_budget, reader.chunk_cache_bytes());
  return frames_per_batch(static_cast<double>(memory) / kBatchesInFlight, bytes_per_frame, reader.kp_lengths());
}

// Storage for a batch of up to `frames` frames (halos included), reserved once so that batches
// recycled through the pipeline never reallocate (a fresh allocation costs
// page faults on every first touch).
ExtractedBatch empty_batch(int64_t frames, bool indicators) {
  ExtractedBatch batch;
  const size_t cells = static_cast<size_t>(frames) * kNumPhrases;
  batch.motion.joints.reserve(static_cast<size_t>(frames) * kNumJoints * 3);
  batch.kp.reserve(cells);
  if (indicators) batch.indicators.reserve(cells);
  return batch;
}

// Runs `body` and, if it throws, keeps the first exception and closes the
// queues so every other stage stops instead of waiting.
class StageErrors {
 public:
  template <typename Body, typename... Queues>
  void guard(Body&& body, Queues&... queues) {
    try {
      body();
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!first_) first_ = std::current_exception();
      (queues.close(), ...);
    }
  }
  void rethrow() {
    if (first_) std::rethrow_exception(first_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr first_;
};

}  // namespace

ExtractSummary run_extract(const ExtractRequest& request) {
  const auto t0 = Clock::now();
  check_output_is_not_input(request.output, std::array{request.corpus});
  CorpusReader reader = CorpusReader::open(request.corpus);
  // A KP file's sequences are found by name: each must be one sequence.
  check_sequence_names(request.corpus + ": dataset '/names'", reader.names());
  const Catalog& catalog = Catalog::get(request.profile);
  ExtractSettings settings{request.profile, request.threshold.value_or(default_threshold(request.profile)),
                           phrase_availability(reader.skeleton(), catalog)};
  // Declared before every user, so it goes last.
  ThreadPool pool(request.threads);
  std::unique_ptr<Extractor> extractor = make_extractor(request.device, settings, pool);

  const int64_t budget = frame_budget(request, reader);
  const std::vector<SequenceRange> batches = plan_split_batches(reader.kp_lengths(), budget);
  int64_t total_frames = 0;
  for (const SequenceRange& b : batches) total_frames += b.frames;

  KpFileHeader header;
  for (const Phrase& p : catalog.phrases()) header.phrases.push_back(p.id());
  header.available = settings.available;
  header.threshold = settings.threshold;
  header.profile = profile_id(request.profile);
  header.device = extractor->device_name();
  header.engine_version = KPE_VERSION;
  header.skeleton = reader.skeleton().name;
  header.source = request.corpus;
  header.with_indicators = request.indicators;
  header.compression = request.compression;
  header.total_frames = total_frames;
  KpWriter writer(request.output, header, request.force, pool);

  ExtractSummary summary;
  summary.device = header.device;
  summary.sequences = reader.sequences();
  summary.frames = total_frames;
  summary.batches = static_cast<int64_t>(batches.size());

  BoundedQueue<ExtractedBatch> free_batches(kBatchesInFlight), to_compute(1), to_write(1);
  for (int64_t b = 0; b < kBatchesInFlight; ++b) free_batches.push(empty_batch(budget + 2, request.indicators));
  StageErrors errors;
  Progress progress("extract", total_frames, request.quiet, "frames");

  const auto read_batches = [&] {
    errors.guard([&] {
      for (const SequenceRange& b : batches) {
        std::optional<ExtractedBatch> batch = free_batches.pop();
        if (!batch) return;
        const auto t = Clock::now();
        batch->range = b;
        reader.read_into(b, batch->motion, pool);
        summary.read_seconds += seconds_since(t);
        if (!to_compute.push(std::move(*batch))) return;
      }
      to_compute.close();
    }, free_batches, to_compute, to_write);
  };
  const auto write_batches = [&] {
    errors.guard([&] {
      while (std::optional<ExtractedBatch> batch = to_write.pop()) {
        const auto t = Clock::now();
        // The halo rows are written by the batches they belong to.
        const SequenceRange& range = batch->range;
        const size_t skip = static_cast<size_t>(range.halo_before()) * kNumPhrases;
        writer.append(batch->kp.data() + skip, request.indicators ? batch->indicators.data() + skip : nullptr,
                      range.frames, offsets_without_halos(range, batch->motion.offsets), batch->motion.names,
                      range.split_after);
        summary.write_seconds += seconds_since(t);
        progress.advance(range.frames);
        free_batches.push(std::move(*batch));
      }
    }, free_batches, to_compute, to_write);
  };
  // A stage thread the system refuses is an error like any other: the
  // queues close, the stage already started stops, and it is joined.
  std::thread read_stage, write_stage;
  errors.guard([&] {
    read_stage = std::thread(read_batches);
    write_stage = std::thread(write_batches);
  }, free_batches, to_compute, to_write);
  errors.guard([&] {
    while (std::optional<ExtractedBatch> batch = to_compute.pop()) {
      const auto t = Clock::now();
      const size_t cells = static_cast<size_t>(batch->motion.frames()) * kNumPhrases;
      batch->kp.resize(cells);
      if (request.indicators) batch->indicators.resize(cells);
      extractor->extract(view_of(batch->motion),
                         {batch->kp.data(), request.indicators ? batch->indicators.data() : nullptr});
      summary.compute_seconds += seconds_since(t);
      if (!to_write.push(std::move(*batch))) return;
    }
    to_write.close();
  }, free_batches, to_compute, to_write);
  if (read_stage.joinable()) read_stage.join();
  if (write_stage.joinable()) write_stage.join();
  errors.rethrow();

  const auto t = Clock::now();
  writer.commit();
  summary.write_seconds += seconds_since(t);
  progress.finish();
  summary.total_seconds = seconds_since(t0);
  return summary;
}

}  // namespace kpe
