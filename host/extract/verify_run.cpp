#include "host/extract/verify_run.h"

#include <cstdio>

#include "engine/kp/extract_cpu.h"
#include "engine/motion/skeleton.h"
#include "host/pipeline/batch_plan.h"
#include "host/extract/extractor_factory.h"
#include "host/hdf5/corpus_file.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

struct Extraction {
  std::vector<int8_t> kp;
  std::vector<float> indicators;
};

Extraction extract_with(Extractor& extractor, const MotionBatch& batch) {
  const size_t cells = static_cast<size_t>(batch.frames()) * kNumPhrases;
  Extraction e{std::vector<int8_t>(cells), std::vector<float>(cells)};
  extractor.extract(view_of(batch), {e.kp.data(), e.indicators.data()});
  return e;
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

  // Two extractions with indicators per frame: 2 x (392 + 4 x 392) bytes.
  const int64_t budget = std::max<int64_t>(1, request.memory_budget / (2 * 5 * kNumPhrases + 1024));

  VerifyReport report;
  report.device = device->device_name();
  report.threshold = settings.threshold;
  report.sequences = reader.sequences();
  Progress progress("verify", reader.kp_frames(0, reader.sequences()), request.quiet);
  for (const SequenceRange& range : plan_batches(reader.kp_lengths(), budget)) {
    const MotionBatch batch = reader.read(range.first, range.count, pool);
    const Extraction reference = extract_with(cpu, batch);
    const Extraction other = extract_with(*device, batch);
    report.comparison.add(compare_kp(catalog, settings.threshold, batch.frames(), reference.kp.data(),
                                     reference.indicators.data(), other.kp.data(),
                                     other.indicators.data()));
    report.frames += batch.frames();
    progress.advance(batch.frames());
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
