// Decoding throughput of the CPU decoder or the Vulkan decoder on the paper's
// decoder size (d_model 256, 4 heads, ff 1024, 4 layers, 263 outputs, 120
// frames per sequence) for several batch sizes: sequences/s and GFLOP/s (on
// Vulkan also the device time of the submissions, from GPU timestamps). It
// first checks the decoder against a PyTorch fixture and exits 1 if it
// differs. Without a Vulkan device, --device vulkan exits 77 (skipped), or 1
// when the CI environment variable is set.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_batches.h"
#include "bench/bench_check.h"
#include "engine/base/error.h"
#include "engine/decode/cpu_decoder.h"
#include "host/decode/vulkan_decoder.h"
#include "tests/engine/decode/decoder_fixtures.h"

namespace {

using namespace kpe;
using namespace kpe::decode;
using Clock = std::chrono::steady_clock;

constexpr const char* kName = "bench_decode";
constexpr const char* kUsage =
    "usage: bench_decode [--device cpu|vulkan|vulkan:N] [--batches 1,16,256,1024] [--frames 120] [--threads 2]\n"
    "                    [--seconds 1] [--chunk-frames N] [--submission-frames N]\n"
    "  Decodes batches of latents with a random decoder of the paper's size (d_model 256, 4 heads,\n"
    "  ff 1024, 4 layers, output 263) on the CPU path or the Vulkan decoder and prints sequences/s\n"
    "  and GFLOP/s per batch size (each batch repeated for at least --seconds; on Vulkan also\n"
    "  GFLOP/s of the device time from GPU timestamps). Checks the decoder against the PyTorch\n"
    "  fixture " KPE_DECODE_FIXTURES "/d256_h4_l1_ff1024_gelu_post_hml3d.h5 first (exit 1 if it differs).\n"
    "  --chunk-frames: frames the CPU decoder packs per chunk (default CpuDecoder::kDefaultChunkFrames).\n"
    "  --submission-frames: frames the Vulkan decoder packs per submission (default: its own).\n"
    "  Without a Vulkan device --device vulkan exits 77, or 1 when CI is set.\n"
    "  The PyTorch figure on the same machine: tools/bench_decoder_torch.py.\n";

// Builds the decoder under test for a (checked) set of weights.
using DecoderMaker = std::function<std::unique_ptr<Decoder>(const DecoderWeights&)>;

DecoderWeights random_decoder(const DecoderConfig& config) {
  DecoderWeights w{config, kpe_bench::random_tensors(required_tensors(config))};
  check_weights(w, "bench decoder");
  return w;
}

// Multiply-adds x 2 of what the decoder computes per sequence of `frames`
// (cross-attention: two d x d products per sequence and layer).
double flops_per_sequence(const DecoderConfig& c, int64_t frames) {
  const double t = double(frames), d = c.d_model, ff = c.dim_feedforward;
  const double layer = 2 * t * d * 3 * d + 2 * 2 * t * t * d + 2 * t * d * d + 2 * 2 * t * d * ff + 2 * 2 * d * d;
  return c.num_layers * layer + 2 * t * d * c.output_dim;
}

void check_against_pytorch(const DecoderMaker& make) {
  const std::string path = std::string(KPE_DECODE_FIXTURES) + "/d256_h4_l1_ff1024_gelu_post_hml3d.h5";
  const test::DecoderFixture f = test::load_decoder_fixture(path);
  const std::unique_ptr<Decoder> decoder = make(f.weights);
  std::vector<float> out(f.expected.size());
  decoder->decode({f.latents.z, f.latents.lengths, f.latents.labels}, out.data());
  const int64_t bad = test::first_mismatch(out, f.expected);
  if (bad >= 0)
    kpe_bench::fail_check(kName, path + ": value " + std::to_string(bad) + " is " + std::to_string(out[bad]) +
                                     ", PyTorch " + std::to_string(f.expected[bad]));
}

}  // namespace

int main(int argc, char** argv) {
  std::string device = "cpu";
  int64_t submission_frames = 0;
  kpe_bench::BatchOptions options;
  options.chunk_frames = CpuDecoder::kDefaultChunkFrames;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--device" && has_value) {
      device = argv[++i];
    } else if (a == "--submission-frames" && has_value) {
      submission_frames = std::stoll(argv[++i]);
    } else if (!kpe_bench::read_batch_option(argc, argv, i, options)) {
      std::fputs(kUsage, stderr);
      return 2;
    }
  }
  std::vector<int64_t>& batches = options.batches;
  const int64_t frames = options.frames, chunk_frames = options.chunk_frames;
  const int threads = options.threads;
  const double min_seconds = options.min_seconds;
  const bool vulkan = device != "cpu";
  if (batches.empty()) batches = vulkan ? std::vector<int64_t>{1, 16, 256} : std::vector<int64_t>{1, 16, 256, 1024};
  ThreadPool pool(threads);
  std::unique_ptr<vk::Context> context;
  if (vulkan) context = kpe_bench::open_device_or_exit(device, kName);
  const DecoderMaker make = [&](const DecoderWeights& w) -> std::unique_ptr<Decoder> {
    if (vulkan) return std::make_unique<VulkanDecoder>(*context, w, submission_frames);
    return std::make_unique<CpuDecoder>(w, pool, chunk_frames);
  };
  check_against_pytorch(make);

  const DecoderConfig config{.d_model = 256, .nhead = 4, .num_layers = 4, .dim_feedforward = 1024,
                             .output_dim = 263, .activation = Activation::gelu};
  const DecoderWeights weights = random_decoder(config);
  const std::unique_ptr<Decoder> decoder = make(weights);
  const auto* on_device = dynamic_cast<const VulkanDecoder*>(decoder.get());
  if (on_device)
    std::printf("Vulkan decoder on %s, d_model 256, 4 heads, ff 1024, 4 layers, output 263, %lld frames, "
                "submissions of up to %lld frames\n",
                decoder->device_name().c_str(), static_cast<long long>(frames),
                static_cast<long long>(on_device->max_frames_per_submission()));
  else
    std::printf("CPU decoder, d_model 256, 4 heads, ff 1024, 4 layers, output 263, %lld frames, %d threads, "
                "chunks of %lld frames\n",
                static_cast<long long>(frames), pool.threads(), static_cast<long long>(chunk_frames));
  std::printf("%8s %12s %10s %10s%s\n", "batch", "sequences/s", "GFLOP/s", "ms/batch",
              on_device ? "  device GFLOP/s  device ms/batch" : "");
  std::mt19937 rng(3);
  std::normal_distribution<float> normal;
  for (int64_t n : batches) {
    std::vector<float> z(n * config.d_model);
    for (float& v : z) v = normal(rng);
    const std::vector<int64_t> lengths(n, frames);
    std::vector<float> out(n * frames * config.output_dim);
    decoder->decode({z, lengths, {}}, out.data());  // warm-up: buffers, caches, recordings
    int64_t runs = 0;
    double elapsed = 0, device_seconds = 0;
    const auto t0 = Clock::now();
    do {
      decoder->decode({z, lengths, {}}, out.data());
      ++runs;
      if (on_device) device_seconds += on_device->last_times().kernel_seconds;
      elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    } while (elapsed < min_seconds);
    const double per_second = runs * n / elapsed, flops = flops_per_sequence(config, frames);
    std::printf("%8lld %12.1f %10.1f %10.2f", static_cast<long long>(n), per_second, per_second * flops / 1e9,
                1e3 * elapsed / runs);
    if (on_device && device_seconds > 0)
      std::printf("  %14.1f  %15.2f", runs * n * flops / device_seconds / 1e9, 1e3 * device_seconds / runs);
    std::printf("\n");
  }
  return 0;
}
