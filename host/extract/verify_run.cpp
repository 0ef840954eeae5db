#include "host/extract/verify_run.h"

#include <cstdio>

#include "engine/kp/extract_cpu.h"
#include "engine/kp/phrase_availability.h"
#include "engine/motion/skeleton.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_file.h"
#include "host/pipeline/batch_plan.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

struct Extraction {
  std::vector<int8_t> kp;
  std::vector<float> indicators;
};

// Into `e`, reusing its storage from the last batch.
void extract_with(Extractor& extractor, const MotionBatch& batch, Extraction& e) {
  const size_t cells = static_cast<size_t>(batch.frames()) * kNumPhrases;
  e.kp.resize(cells);
  e.indicators.resize(cells);
  extractor.extract(view_of(batch), {e.kp.data(), e.indicators.data()});
}

}  // namespace

VerifyReport run_verify(const VerifyRequest& request) {
  CorpusReader reader = CorpusReader::open(request.corpus);
  const Catalog& catalog = Catalog::get(request.profile);
  const ExtractSettings settings{request.profile,
                                 request.threshold.value_or(default_threshold(request.profile)),
                                 phrase_availability(reader.skeleton(), catalog)};
  ThreadPool pool(0);
  CpuExtractor cpu(settings, pool);
  std::unique_ptr<Extractor> device = make_extractor(request.device, settings, pool);

  // Per KP frame: its source frames, its KP-form joints and two extractions
  // with indicators (2 x (392 + 4 x 392) bytes); the reader's chunk cache
  // comes out of the budget first (batch_memory).
  const double bytes_per_frame = reader.read_bytes_per_kp_frame() + 2 * 5 * kNumPhrases;
  const int64_t memory = batch_memory(request.memory_budget, reader.chunk_cache_bytes());
  const int64_t budget = frames_per_batch(static_cast<double>(memory), bytes_per_frame, reader.kp_lengths());

  VerifyReport report;
  report.device = device->device_name();
  report.threshold = settings.threshold;
  report.sequences = reader.sequences();
  Progress progress("verify", reader.kp_frames(0, reader.sequences()), request.quiet, "frames");
  // Sequences longer than a batch are split, as in extract; each batch
  // compares its own rows, not the halo rows of its neighbours.
  MotionBatch batch;
  Extraction reference, other;
  for (const SequenceRange& range : plan_split_batches(reader.kp_lengths(), budget)) {
    reader.read_into(range, batch, pool);
    extract_with(cpu, batch, reference);
    extract_with(*device, batch, other);
    const size_t skip = static_cast<size_t>(range.halo_before()) * kNumPhrases;
    report.comparison.add(compare_kp(catalog, settings.threshold, range.frames, reference.kp.data() + skip,
                                     reference.indicators.data() + skip, other.kp.data() + skip,
                                     other.indicators.data() + skip));
    report.frames += range.frames;
    progress.advance(range.frames);
  }
  progress.finish();
  return report;
}

std::string format_verify_report(const VerifyReport& report) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "cpu vs %s: %lld sequences, %lld frames, threshold %g\n",
                report.device.c_str(), static_cast<long long>(report.sequences),
                static_cast<long long>(report.frames), report.threshold);
  out += line;
  std::snprintf(line, sizeof line, "%-5s %14s %12s %16s %14s\n", "type", "cells", "differing",
                "outside 1e-6", "max |d ind|");
  out += line;
  for (int t = 0; t < kNumPhraseTypes; ++t) {
    const TypeComparison& c = report.comparison.types[t];
    std::snprintf(line, sizeof line, "%-5s %14lld %12lld %16lld %14.3g\n",
                  std::string(type_id(static_cast<PhraseType>(t))).c_str(),
                  static_cast<long long>(c.cells), static_cast<long long>(c.differing),
                  static_cast<long long>(c.differing_outside), c.max_indicator_diff);
    out += line;
  }
  out += report.comparison.ok() ? "OK: classes agree wherever the CPU indicator is farther than 1e-6 from the threshold\n"
                                : "FAILED: classes differ where the CPU indicator is farther than 1e-6 from the threshold\n";
  return out;
}

}  // namespace kpe
