// Throughput of the decoder's ops: GFLOP/s of `linear` for the decoder's
// shapes (d_model 256, ff 1024, 263 outputs, 120 frames per sequence) and of
// self-attention (4 heads), on the CPU path and on a Vulkan device (lavapipe
// here; kernel time from GPU timestamps). Before timing, the CPU form is
// checked against float64 on sampled elements and the device against the
// CPU form. Without a Vulkan device it prints the CPU figures and exits 77
// (skipped), or 1 when the CI environment variable is set.
// Usage: bench_decode_ops [--quick] [--device vulkan:N] [--threads N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_check.h"
#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decode_ops.h"
#include "engine/decode/ops/cpu_kernels.h"
#include "host/decode/ops/linear_op.h"
#include "host/decode/ops/self_attention_op.h"
#include "host/vulkan/command_sequence.h"
#include "host/vulkan/device_select.h"

namespace {

using Clock = std::chrono::steady_clock;
using kpe::decode::Activation;
namespace vk = kpe::vk;

constexpr const char* kBench = "bench_decode_ops";
constexpr int kSkipped = 77;
constexpr int64_t kFrames = 120;
// Device against CPU form; CPU form against float64 (sampled).
constexpr double kTolerance = 1e-4;

struct LinearShape {
  int64_t in, out;
  Activation act;
};
// The decoder layer's products: in-projection, out-projection, the
// feed-forward pair, the final layer.
const LinearShape kShapes[] = {{256, 768, Activation::none},
                               {256, 256, Activation::none},
                               {256, 1024, Activation::gelu},
                               {1024, 256, Activation::none},
                               {256, 263, Activation::none}};

std::vector<float> uniform(size_t n, float bound, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(-bound, bound);
  std::vector<float> v(n);
  for (float& x : v) x = d(rng);
  return v;
}

bool close(double actual, double expected) { return std::abs(actual - expected) <= kTolerance * (1 + std::abs(expected)); }

void check_cpu_linear(const std::vector<float>& x, const std::vector<float>& w, const std::vector<float>& bias,
                      const std::vector<float>& y, int64_t rows, const LinearShape& s) {
  std::mt19937 rng(7);
  for (int i = 0; i < 256; ++i) {
    const int64_t m = rng() % rows, n = rng() % s.out;
    double v = bias[n];
    for (int64_t k = 0; k < s.in; ++k) v += static_cast<double>(x[m * s.in + k]) * w[n * s.in + k];
    if (s.act == Activation::gelu) v = 0.5 * v * (1 + std::erf(v / std::sqrt(2.0)));
    if (!close(y[m * s.out + n], v))
      kpe_bench::fail_check(kBench, "CPU linear " + std::to_string(s.in) + "->" + std::to_string(s.out) +
                                        " element [" + std::to_string(m) + ", " + std::to_string(n) + "] is " +
                                        std::to_string(y[m * s.out + n]) + ", float64 gives " + std::to_string(v));
  }
}

void check_device(const std::vector<float>& device, const std::vector<float>& cpu, const std::string& what) {
  for (size_t i = 0; i < cpu.size(); ++i)
    if (!close(device[i], cpu[i]))
      kpe_bench::fail_check(kBench, what + ": device element " + std::to_string(i) + " is " +
                                        std::to_string(device[i]) + ", CPU form " + std::to_string(cpu[i]));
}

// Seconds per call of `body`, over at least `min_seconds` (one call at least).
template <typename Body>
double seconds_per_call(double min_seconds, Body&& body) {
  int calls = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  do {
    body();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < min_seconds);
  return elapsed / calls;
}

struct Device {
  vk::Context& context;
  vk::Buffer upload(const std::vector<float>& v) {
    vk::Buffer b = context.create_buffer(v.size() * sizeof(float));
    context.upload(b, v.data(), v.size() * sizeof(float));
    return b;
  }
  std::vector<float> download(const vk::Buffer& b, size_t n) {
    std::vector<float> v(n);
    context.download(b, v.data(), n * sizeof(float));
    return v;
  }
  // GPU seconds of what `record` records, between two timestamps.
  template <typename Record>
  double run(Record&& record) {
    vk::CommandSequence seq(context);
    seq.begin();
    const uint32_t start = seq.write_timestamp();
    record(seq);
    const uint32_t end = seq.write_timestamp();
    seq.submit();
    seq.wait();
    return seq.elapsed_seconds(start, end);
  }
  // The least of three runs: another process on the cores slows some.
  template <typename Record>
  double best_of(Record&& record) {
    double best = run(record);
    for (int i = 0; i < 2; ++i) best = std::min(best, run(record));
    return best;
  }
};

void bench_linear(kpe::ThreadPool& pool, Device* device, int64_t sequences, double min_seconds) {
  const int64_t rows = sequences * kFrames;
  for (const LinearShape& s : kShapes) {
    const auto x = uniform(rows * s.in, 1.0f, 1), w = uniform(s.out * s.in, 1.0f / std::sqrt(float(s.in)), 2),
               bias = uniform(s.out, 0.1f, 3);
    std::vector<float> y(rows * s.out);
    auto cpu = [&] {
      kpe::decode::linear(x.data(), rows, s.in, w.data(), bias.data(), s.out, s.act, nullptr, y.data(), pool);
    };
    cpu();
    check_cpu_linear(x, w, bias, y, rows, s);
    const double flop = 2.0 * rows * s.in * s.out;
    std::printf("linear %5lld x %4lld -> %4lld %-4s  cpu %7.1f GFLOP/s", static_cast<long long>(rows),
                static_cast<long long>(s.in), static_cast<long long>(s.out), s.act == Activation::gelu ? "gelu" : "",
                flop / seconds_per_call(min_seconds, cpu) * 1e-9);
    if (device) {
      vk::Buffer dx = device->upload(x), dw = device->upload(w), db = device->upload(bias),
                 dy = device->context.create_buffer(y.size() * sizeof(float));
      const vk::TensorView vx{&dx, 0, {rows, s.in}}, vw{&dw, 0, {s.out, s.in}}, vb{&db, 0, {s.out}},
          vy{&dy, 0, {rows, s.out}};
      // Both load forms: texel (the decoder's on a CPU driver), vec4 storage
      // buffers (its choice on GPUs: host/vulkan/device_kind.h).
      for (auto loads : {kpe::decode::Loads::texel_buffers, kpe::decode::Loads::storage_buffers}) {
        kpe::decode::LinearOp op(device->context, loads);
        auto record = [&](vk::CommandSequence& seq) { op.record(seq, vx, vw, &vb, s.act, nullptr, vy); };
        device->run(record);  // builds the pipeline
        check_device(device->download(dy, y.size()), y, "linear " + std::to_string(s.in) + "->" + std::to_string(s.out));
        std::printf("  %s %6.2f GFLOP/s", op.kernel_for(vx, vw).name().c_str(), flop / device->best_of(record) * 1e-9);
      }
    }
    std::printf("\n");
  }
}

void bench_attention(kpe::ThreadPool& pool, Device* device, int64_t sequences, double min_seconds) {
  const int64_t width = 256, rows = sequences * kFrames;
  const int heads = 4;
  std::vector<int64_t> offsets{0};
  for (int64_t s = 0; s < sequences; ++s) offsets.push_back(offsets.back() + kFrames);
  const auto qkv = uniform(rows * 3 * width, 1.5f, 4);
  std::vector<float> out(rows * width);
  auto cpu = [&] { kpe::decode::self_attention(qkv.data(), offsets, width, heads, out.data(), pool); };
  cpu();
  // q k^T and p v: 2 L^2 d flops each per sequence.
  const double flop = 4.0 * sequences * kFrames * kFrames * width;
  std::printf("attention %lld x %lld frames, d %lld, %d heads  cpu %7.1f GFLOP/s", static_cast<long long>(sequences),
              static_cast<long long>(kFrames), static_cast<long long>(width), heads,
              flop / seconds_per_call(min_seconds, cpu) * 1e-9);
  if (device) {
    kpe::decode::SelfAttentionOp op(device->context);
    const std::vector<uint32_t> words(offsets.begin(), offsets.end());
    vk::Buffer dqkv = device->upload(qkv), doff = device->context.create_buffer(words.size() * 4),
               dout = device->context.create_buffer(out.size() * sizeof(float));
    device->context.upload(doff, words.data(), words.size() * 4);
    const vk::TensorView vq{&dqkv, 0, {rows, 3 * width}}, vo{&doff, 0, {sequences + 1}, vk::ElementType::uint32},
        vout{&dout, 0, {rows, width}};
    auto record = [&](vk::CommandSequence& seq) { op.record(seq, vq, vo, offsets, heads, vout); };
    device->run(record);
    check_device(device->download(dout, out.size()), out, "attention");
    std::printf("  vulkan %6.2f GFLOP/s", flop / device->best_of(record) * 1e-9);
  }
  std::printf("\n");
}

std::string missing_device_reason() {
  try {
    return vk::list_devices().empty() ? "no Vulkan device found" : "";
  } catch (const kpe::Error& error) {
    return error.what();
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string device_spec = "vulkan";
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--device") && i + 1 < argc) device_spec = argv[++i];
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else {
      const bool help = !std::strcmp(argv[i], "--help");
      std::fprintf(help ? stdout : stderr,
                   "usage: bench_decode_ops [--quick] [--device vulkan:N] [--threads N]\n"
                   "  GFLOP/s of the decoder's linear shapes and attention for batches of 16 and 256\n"
                   "  sequences of %lld frames, CPU path and Vulkan; --quick: 2 sequences, one run each\n",
                   static_cast<long long>(kFrames));
      return help ? 0 : 2;
    }
  }
  try {
    kpe::ThreadPool pool(threads);
    std::printf("cpu: %d threads, %s kernels\n", pool.threads(), kpe::decode::cpu_kernels().isa);
    std::unique_ptr<vk::Context> context;
    const std::string reason = missing_device_reason();
    if (reason.empty()) {
      context = vk::Context::create(device_spec);
      std::printf("device: %s\n", context->info().name.c_str());
    }
    std::optional<Device> device;
    if (context) device.emplace(Device{*context});
    Device* dev = device ? &*device : nullptr;
    const double min_seconds = quick ? 0 : 0.5;
    for (int64_t sequences : quick ? std::vector<int64_t>{2} : std::vector<int64_t>{16, 256}) {
      bench_linear(pool, dev, sequences, min_seconds);
      bench_attention(pool, dev, sequences, min_seconds);
    }
    if (!context) {
      const char* ci = std::getenv("CI");
      if (ci && *ci) {
        std::fprintf(stderr, "%s: %s (CI is set, so a missing device is a failure)\n", kBench, reason.c_str());
        return 1;
      }
      std::printf("%s: vulkan skipped: %s (set CI=1 to make this a failure)\n", kBench, reason.c_str());
      return kSkipped;
    }
  } catch (const kpe::Error& error) {
    std::fprintf(stderr, "%s: %s\n", kBench, error.what());
    return 1;
  }
  return 0;
}
