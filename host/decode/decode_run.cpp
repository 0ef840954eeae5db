#include "host/decode/decode_run.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "engine/base/thread_pool.h"
#include "engine/import/humanml3d_features.h"
#include "engine/io/npy.h"
#include "host/decode/decode_output.h"
#include "host/decode/decoder_factory.h"
#include "host/decode/decoder_file.h"
#include "host/decode/latents_file.h"
#include "host/hdf5/atomic_output.h"
#include "host/hdf5/corpus_writer.h"
#include "host/hdf5/same_file.h"
#include "host/hdf5/sequence_names.h"
#include "host/pipeline/progress.h"

namespace kpe {
namespace {

using Clock = std::chrono::steady_clock;
using decode::OutputKind;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kDefaultThreshold = 1e-4;

void check_request(const DecodeRequest& r, const decode::DecoderConfig& config) {
  if (r.batch < 1) throw Error("--batch " + std::to_string(r.batch) + " is not a positive number of sequences");
  if (r.threshold && (!(*r.threshold >= 0.0) || !std::isfinite(*r.threshold)))
    throw Error("--threshold " + std::to_string(*r.threshold) + " is not a non-negative number");
  if (r.threshold && config.output != OutputKind::kp)
    throw Error(r.weights + ": --threshold applies to KP decoders; this decoder's output is " +
                decode::output_kind_name(config.output));
  if (r.to_corpus && config.output != OutputKind::humanml3d)
    throw Error(r.weights + ": --to-corpus needs a humanml3d decoder; this decoder's output is " +
                decode::output_kind_name(config.output));
  if (!r.to_corpus && (!r.mean_path.empty() || !r.std_path.empty())) throw Error("--mean and --std apply to --to-corpus");
  if (r.mean_path.empty() != r.std_path.empty()) throw Error("--mean and --std go together");
}

std::vector<float> read_feature_vector(const std::string& path) {
  NpyArray<float> a = read_npy_file<float>(path);
  if (static_cast<int64_t>(a.data.size()) != kHumanml3dFeatureWidth)
    throw InputError(path + ": holds " + std::to_string(a.data.size()) + " values, expected " +
                     std::to_string(kHumanml3dFeatureWidth) + " (one per HumanML3D feature)");
  return std::move(a.data);
}

// Sequence after sequence of decoded features -> joints in a corpus.
class CorpusSink {
 public:
  // The normalisation files are read first: a bad one stops the run before
  // the output exists.
  CorpusSink(const DecodeRequest& r, int64_t total_frames)
      : mean_(r.mean_path.empty() ? std::vector<float>() : read_feature_vector(r.mean_path)),
        std_(r.std_path.empty() ? std::vector<float>() : read_feature_vector(r.std_path)),
        writer_(r.output, header(), r.force, {.total_frames = total_frames}) {}

  void append(const std::string& name, float* features, int64_t frames) {
    std::span<float> rows(features, static_cast<size_t>(frames) * kHumanml3dFeatureWidth);
    if (!mean_.empty()) denormalize_features(rows, kHumanml3dFeatureWidth, mean_, std_);
    writer_.append(name, recover_from_ric(features, frames, kHumanml3dFeatureWidth));
  }
  void commit() { writer_.commit(); }

 private:
  static CorpusHeader header() {
    return {.skeleton = "humanml3d", .num_joints = kHumanml3dJoints, .fps = kHumanml3dFps, .up_axis = "y",
            .units = "m"};
  }
  std::vector<float> mean_, std_;
  CorpusWriter writer_;
};

}  // namespace

DecodeSummary run_decode(const DecodeRequest& request) {
  const auto t0 = Clock::now();
  check_output_is_not_input(request.output, std::array{request.weights, request.latents, request.mean_path,
                                                       request.std_path});
  const decode::DecoderWeights weights = read_decoder_weights(request.weights);
  const decode::DecoderConfig& config = weights.config;
  check_request(request, config);
  const decode::Latents latents = read_latents(request.latents, config);
  if (request.to_corpus) {
    check_sequence_names(request.latents + ": dataset '/names'", latents.names);
    for (int64_t s = 0; s < latents.count(); ++s)
      if (latents.lengths[s] < 2)
        throw InputError(request.latents + ": sequence " + shown_text(latents.names[s]) +
                         " has 1 frame; a corpus sequence needs at least 2");
  }
  // Declared before every user, so it goes last.
  ThreadPool pool(request.threads);
  std::unique_ptr<decode::Decoder> decoder = make_decoder(request.device, weights, pool);

  std::vector<int64_t> offsets{0};
  for (int64_t length : latents.lengths) offsets.push_back(offsets.back() + length);
  const int64_t total_frames = offsets.back();
  const bool kp = config.output == OutputKind::kp;
  const double threshold = request.threshold.value_or(kDefaultThreshold);

  std::optional<AtomicOutput> output;
  std::optional<DecodeOutputFile> file;
  std::optional<CorpusSink> corpus;
  if (request.to_corpus) {
    corpus.emplace(request, total_frames);
  } else {
    output.emplace(request.output, request.force);
    file.emplace(output->temp_path(), request.output, total_frames, config.output_dim, kp);
  }

  DecodeSummary summary;
  summary.device = decoder->device_name();
  summary.sequences = latents.count();
  summary.frames = total_frames;
  Progress progress("decode", total_frames, request.quiet, "frames");
  std::vector<float> values;
  std::vector<int8_t> classes;
  const int d = config.d_model;
  for (int64_t first = 0; first < latents.count(); first += request.batch) {
    const int64_t count = std::min(request.batch, latents.count() - first);
    const decode::DecodeBatch batch{
        std::span<const float>(latents.z).subspan(first * d, count * d),
        std::span<const int64_t>(latents.lengths).subspan(first, count),
        latents.labels.empty() ? std::span<const int64_t>() : std::span<const int64_t>(latents.labels).subspan(first, count)};
    const int64_t rows = offsets[first + count] - offsets[first];
    values.resize(static_cast<size_t>(rows) * config.output_dim);
    const auto t = Clock::now();
    decoder->decode(batch, values.data());
    summary.decode_seconds += seconds_since(t);
    ++summary.batches;
    if (corpus) {
      for (int64_t s = first; s < first + count; ++s)
        corpus->append(latents.names[s], values.data() + (offsets[s] - offsets[first]) * config.output_dim,
                       latents.lengths[s]);
    } else {
      if (kp) {
        classes.resize(values.size());
        decode::classify_outputs(values, threshold, classes.data());
      }
      file->write_rows(offsets[first], rows, values, classes);
    }
    progress.advance(rows);
  }
  if (corpus) {
    corpus->commit();
  } else {
    file->finish(offsets, latents.names,
                 {decoder->device_name(), decode::architecture_name(config.architecture),
                  decode::output_kind_name(config.output), request.weights, request.latents, threshold, kp});
    file.reset();
    output->commit();
  }
  progress.finish();
  summary.total_seconds = seconds_since(t0);
  return summary;
}

}  // namespace kpe
