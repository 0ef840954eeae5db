#include "host/encode/encode_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decoder_config.h"
#include "host/encode/encode_output.h"
#include "host/encode/encoder_factory.h"
#include "host/encode/encoder_file.h"
#include "host/encode/features_file.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/same_file.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

EncodeSummary run_encode(const EncodeRequest& request) {
  const auto t0 = Clock::now();
  check_output_is_not_input(request.output, std::array{request.weights, request.features});
  if (request.batch < 1)
    throw Error("--batch " + std::to_string(request.batch) + " is not a positive number of sequences");
  const encode::EncoderWeights weights = read_encoder_weights(request.weights);
  const encode::EncoderConfig& config = weights.config;
  const FeaturesFile features(request.features, config);
  // Declared before every user, so it goes last.
  ThreadPool pool(request.threads);
  std::unique_ptr<encode::Encoder> encoder = make_encoder(request.device, weights, pool);

  AtomicOutput output(request.output, request.force);
  std::optional<EncodeOutputFile> file;
  file.emplace(output.temp_path(), request.output, features.count(), config.d_model, config.has_logvar);

  const std::vector<int64_t>& offsets = features.offsets();
  const bool labelled = config.num_classes > 0;
  EncodeSummary summary;
  summary.device = encoder->device_name();
  summary.sequences = features.count();
  summary.frames = offsets.back();
  Progress progress("encode", summary.frames, request.quiet, "frames");
  const size_t d = static_cast<size_t>(config.d_model);
  std::vector<float> mu, logvar;
  std::vector<int64_t> offsets_in_batch;
  for (int64_t first = 0; first < features.count(); first += request.batch) {
    const int64_t count = std::min(request.batch, features.count() - first);
    const std::vector<float> x = features.read_sequences(first, count);
    encode::batch_offsets(offsets, first, count, offsets_in_batch);
    const std::span<const int64_t> labels =
        labelled ? std::span<const int64_t>(features.labels()).subspan(first, count) : std::span<const int64_t>();
    mu.resize(count * d);
    logvar.resize(config.has_logvar ? count * d : 0);
    const auto t = Clock::now();
    encoder->encode({x, offsets_in_batch, labels}, mu.data(), config.has_logvar ? logvar.data() : nullptr);
    summary.encode_seconds += seconds_since(t);
    ++summary.batches;
    file->write_rows(first, count, mu, logvar);
    progress.advance(offsets_in_batch.back());
  }
  std::vector<int64_t> lengths(features.count());
  for (int64_t s = 0; s < features.count(); ++s) lengths[s] = offsets[s + 1] - offsets[s];
  file->finish(lengths, features.names(), features.labels(),
               {encoder->device_name(), encode::architecture_name(config.architecture),
                decode::output_kind_name(config.input), request.weights, request.features});
  file.reset();
  output.commit();
  progress.finish();
  summary.total_seconds = seconds_since(t0);
  return summary;
}

}  // namespace kpe
