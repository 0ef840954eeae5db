// Encoding throughput of the CPU or the Vulkan encoder on the encoder size (TEMOS's
// ActorAgnosticEncoder: d_model 256, 4 heads, ff 1024, 4 layers, gelu, 263
// input columns, 120 frames per sequence) for several batch sizes:
// sequences/s and GFLOP/s. It first checks the encoder against a PyTorch
// fixture of tests/data/encode and exits 1 if it differs. Without a Vulkan
// device, --device vulkan exits 77 (skipped), or 1 when CI is set. The
// PyTorch figure on the same machine: tools/bench_encoder_torch.py.
#include <cstdio>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_batches.h"
#include "bench/bench_check.h"
#include "engine/encode/cpu_encoder.h"
#include "host/encode/vulkan_encoder.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/engine/encode/encoder_fixtures.h"

namespace {

using namespace kpe;
using namespace kpe::encode;

constexpr const char* kName = "bench_encode";
constexpr const char* kUsage =
    "usage: bench_encode [--device cpu|vulkan|vulkan:N] [--batches 1,16,256] [--frames 120] [--threads 2]\n"
    "                    [--seconds 1] [--chunk-frames N]\n"
    "  Encodes batches of random sequences with a random TEMOS encoder of the issue's size (d_model 256,\n"
    "  4 heads, ff 1024, 4 layers, gelu, input 263) on the CPU path or the Vulkan encoder and prints\n"
    "  sequences/s and GFLOP/s per\n"
    "  batch size (each batch repeated for at least --seconds). Checks the encoder against the PyTorch\n"
    "  fixture " KPE_ENCODE_FIXTURES "/temos_d256_h8_l1_ff64_relu_post_hml3d.h5 first (exit 1 if it differs).\n"
    "  --chunk-frames: token rows the CPU encoder packs per chunk.\n"
    "  Without a Vulkan device --device vulkan exits 77, or 1 when CI is set.\n"
    "  The PyTorch figure on the same machine: tools/bench_encoder_torch.py.\n";

// Builds the encoder under test for a (checked) set of weights.
using EncoderMaker = std::function<std::unique_ptr<Encoder>(const EncoderWeights&)>;

EncoderWeights random_encoder(const EncoderConfig& config) {
  EncoderWeights w{config, kpe_bench::random_tensors(required_tensors(config))};
  check_weights(w, "bench encoder");
  return w;
}

// Multiply-adds x 2 of what the encoder computes per sequence of `frames`
// (t tokens: the frames and the two distribution tokens).
double flops_per_sequence(const EncoderConfig& c, int64_t frames) {
  const double f = double(frames), t = f + distribution_tokens(c), d = c.d_model, ff = c.dim_feedforward;
  const double layer = 2 * t * d * 3 * d + 2 * 2 * t * t * d + 2 * t * d * d + 2 * 2 * t * d * ff;
  return 2 * f * c.input_dim * d + c.num_layers * layer;
}

void check_against_pytorch(const EncoderMaker& make) {
  const test::EncoderFixture f =
      test::load_encoder_fixture(std::string(KPE_ENCODE_FIXTURES) + "/temos_d256_h8_l1_ff64_relu_post_hml3d.h5");
  const std::unique_ptr<Encoder> encoder = make(f.weights);
  std::vector<float> mu(f.expected_mu.size()), logvar(f.expected_logvar.size());
  encoder->encode(f.batch(), mu.data(), logvar.data());
  for (const auto& [actual, expected, what] : {std::tuple{&mu, &f.expected_mu, "mu"},
                                               {&logvar, &f.expected_logvar, "logvar"}})
    if (const int64_t bad = test::first_mismatch(*actual, *expected); bad >= 0)
      kpe_bench::fail_check(kName, f.path + ": " + what + " value " + std::to_string(bad) + " is " +
                                       std::to_string((*actual)[bad]) + ", PyTorch " +
                                       std::to_string((*expected)[bad]));
}

}  // namespace

int main(int argc, char** argv) {
  std::string device = "cpu";
  kpe_bench::BatchOptions options;
  options.chunk_frames = CpuEncoder::kDefaultChunkFrames;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (std::string(argv[i]) == "--device" && i + 1 < argc) {
      device = argv[++i];
    } else if (!kpe_bench::read_batch_option(argc, argv, i, options)) {
      std::fputs(kUsage, stderr);
      return 2;
    }
  }
  std::vector<int64_t>& batches = options.batches;
  const int64_t frames = options.frames, chunk_frames = options.chunk_frames;
  ThreadPool pool(options.threads);
  if (batches.empty()) batches = {1, 16, 256};
  const bool vulkan = device != "cpu";
  std::unique_ptr<vk::Context> context;
  if (vulkan) context = kpe_bench::open_device_or_exit(device, kName);
  const EncoderMaker make = [&](const EncoderWeights& w) -> std::unique_ptr<Encoder> {
    if (vulkan) return std::make_unique<VulkanEncoder>(*context, w);
    return std::make_unique<CpuEncoder>(w, pool, chunk_frames);
  };
  check_against_pytorch(make);

  EncoderConfig config;
  config.d_model = 256;
  config.nhead = 4;
  config.num_layers = 4;
  config.dim_feedforward = 1024;
  config.input_dim = 263;
  config.input = InputKind::humanml3d;
  const EncoderWeights weights = random_encoder(config);
  const std::unique_ptr<Encoder> encoder = make(weights);
  if (vulkan)
    std::printf("Vulkan encoder (temos) on %s, d_model 256, 4 heads, ff 1024, 4 layers, input 263, %lld frames\n",
                encoder->device_name().c_str(), static_cast<long long>(frames));
  else
    std::printf("CPU encoder (temos), d_model 256, 4 heads, ff 1024, 4 layers, input 263, %lld frames, %d threads, "
                "chunks of %lld token rows\n",
                static_cast<long long>(frames), pool.threads(), static_cast<long long>(chunk_frames));
  std::printf("%8s %12s %10s %10s\n", "batch", "sequences/s", "GFLOP/s", "ms/batch");
  std::mt19937 rng(3);
  std::normal_distribution<float> normal;
  for (int64_t n : batches) {
    std::vector<float> x(n * frames * config.input_dim);
    for (float& v : x) v = normal(rng);
    std::vector<int64_t> offsets(n + 1);
    for (int64_t s = 0; s <= n; ++s) offsets[s] = s * frames;
    std::vector<float> mu(n * config.d_model), logvar(n * config.d_model);
    const EncodeBatch batch{x, offsets, {}};
    const auto [runs, elapsed] = kpe_bench::timed_runs(options.min_seconds,
                                                       [&] { encoder->encode(batch, mu.data(), logvar.data()); });
    const double per_second = runs * n / elapsed;
    std::printf("%8lld %12.1f %10.1f %10.2f\n", static_cast<long long>(n), per_second,
                per_second * flops_per_sequence(config, frames) / 1e9, 1e3 * elapsed / runs);
  }
  return 0;
}
