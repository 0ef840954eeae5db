// Extraction throughput on a Vulkan device (lavapipe here) against the CPU
// path: batches of 1 .. 65,536 sequences of 120 frames, and single sequences
// of 10^3 .. 10^6 frames. Kernel time comes from GPU timestamps; upload and
// download are the host copies into and out of the device buffers. Before
// timing, the device's classes and indicators on the same walkers (many short
// sequences and one long one) are checked against the CPU reference with the
// rule of `kpe verify`. Without a Vulkan device it exits 77 (skipped), or 1
// when the CI environment variable is set.
// Usage: bench_extract_vulkan [--quick] [--device vulkan:N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_check.h"
#include "engine/base/error.h"
#include "engine/kp/extract_cpu.h"
#include "engine/kp/kp_compare.h"
#include "engine/motion/synthetic_motion.h"
#include "host/extract/vulkan_extractor.h"
#include "host/vulkan/device_select.h"

namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kBench = "bench_extract_vulkan";
constexpr int kSkipped = 77;  // CTest's SKIP_RETURN_CODE for this benchmark
// Indicators of the device path agree with the float64 reference within this
// (the tolerance the Vulkan tests and README state).
constexpr double kIndicatorTolerance = 1e-5;

kpe::MotionBatch batch_of(int64_t sequences, int64_t frames) {
  kpe::MotionBatch batch;
  // A few distinct walkers repeated: generating 65,536 would dominate the run.
  std::vector<std::vector<float>> walks;
  for (int s = 0; s < 8; ++s) walks.push_back(kpe::synthetic_walk(frames, 100 + s));
  for (int64_t n = 0; n < sequences; ++n) batch.append("s" + std::to_string(n), walks[n % 8]);
  return batch;
}

struct Extraction {
  std::vector<int8_t> kp;
  std::vector<float> indicators;
};

Extraction extract_with(kpe::Extractor& extractor, const kpe::MotionBatch& batch) {
  Extraction e;
  e.kp.resize(static_cast<size_t>(batch.frames()) * kpe::kNumPhrases);
  e.indicators.resize(e.kp.size());
  extractor.extract(kpe::view_of(batch), {e.kp.data(), e.indicators.data()});
  return e;
}

void check_against_cpu(const kpe::MotionBatch& batch, kpe::VulkanExtractor& gpu, kpe::CpuExtractor& cpu,
                       const kpe::ExtractSettings& settings) {
  const Extraction reference = extract_with(cpu, batch), device = extract_with(gpu, batch);
  const kpe::KpComparison c =
      kpe::compare_kp(kpe::Catalog::get(settings.profile), settings.threshold, batch.frames(), reference.kp.data(),
                      reference.indicators.data(), device.kp.data(), device.indicators.data());
  for (int t = 0; t < kpe::kNumPhraseTypes; ++t) {
    const kpe::TypeComparison& type = c.types[t];
    const std::string name(kpe::type_id(static_cast<kpe::PhraseType>(t)));
    if (type.differing_outside > 0)
      kpe_bench::fail_check(kBench, name + ": " + std::to_string(type.differing_outside) + " of " +
                                        std::to_string(type.cells) +
                                        " classes differ from the CPU reference outside the 1e-6 margin");
    if (!(type.max_indicator_diff < kIndicatorTolerance))
      kpe_bench::fail_check(kBench, name + ": indicators differ from the CPU reference by up to " +
                                        std::to_string(type.max_indicator_diff));
  }
  std::printf("checked against the CPU reference: %lld frames in %lld dispatches, classes agree outside the "
              "1e-6 margin, indicators within 1e-5\n",
              static_cast<long long>(batch.frames()), static_cast<long long>(gpu.last_times().dispatches));
}

// Empty when a Vulkan device exists; else why there is none.
std::string missing_device_reason() {
  try {
    return kpe::vk::list_devices().empty() ? "no Vulkan device found" : "";
  } catch (const kpe::Error& error) {
    return error.what();
  }
}

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void measure(const char* label, const kpe::MotionBatch& batch, kpe::VulkanExtractor& gpu,
             kpe::CpuExtractor& cpu, int repeats) {
  const int64_t frames = batch.frames();
  std::vector<int8_t> kp(static_cast<size_t>(frames) * kpe::kNumPhrases);
  double best_gpu = 1e30, best_cpu = 1e30;
  kpe::VulkanTimes times;
  for (int r = 0; r < repeats; ++r) {
    auto t0 = Clock::now();
    gpu.extract(kpe::view_of(batch), {kp.data(), nullptr});
    const double t = seconds(t0);
    if (t < best_gpu) best_gpu = t, times = gpu.last_times();
    t0 = Clock::now();
    cpu.extract(kpe::view_of(batch), {kp.data(), nullptr});
    best_cpu = std::min(best_cpu, seconds(t0));
  }
  std::printf("%-22s %9lld frames  vulkan: kernel %8.2f M/s  end-to-end %7.2f M/s (kernel %.4f s, upload %.4f s, "
              "download %.4f s, %lld dispatches)  cpu: %7.2f M/s\n",
              label, static_cast<long long>(frames), frames / times.kernel_seconds / 1e6, frames / best_gpu / 1e6,
              times.kernel_seconds, times.upload_seconds, times.download_seconds,
              static_cast<long long>(times.dispatches), frames / best_cpu / 1e6);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string device = "vulkan";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--device") && i + 1 < argc) device = argv[++i];
    else {
      const bool help = !std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h");
      std::fprintf(help ? stdout : stderr, "usage: bench_extract_vulkan [--quick] [--device vulkan:N]\n");
      return help ? 0 : 2;
    }
  }
  if (const std::string reason = missing_device_reason(); !reason.empty()) {
    const char* ci = std::getenv("CI");
    if (ci != nullptr && *ci != '\0') {
      std::fprintf(stderr, "%s: %s (CI is set, so a missing device is a failure)\n", kBench, reason.c_str());
      return 1;
    }
    std::printf("%s: skipped: %s (set CI=1 to make this a failure)\n", kBench, reason.c_str());
    return kSkipped;
  }
  const kpe::ExtractSettings settings{kpe::Profile::paper, 1e-4, {}};
  auto gpu = kpe::VulkanExtractor::open(device, settings);
  kpe::ThreadPool pool(0);
  kpe::CpuExtractor cpu(settings, pool);
  std::printf("device %s; dispatches of up to %lld frames\n", gpu->device_name().c_str(),
              static_cast<long long>(gpu->max_frames_per_dispatch()));
  {  // First use compiles the pipeline (lavapipe: LLVM); keep it out of the figures.
    const auto t0 = Clock::now();
    const kpe::MotionBatch warm = batch_of(1, 120);
    std::vector<int8_t> kp(static_cast<size_t>(warm.frames()) * kpe::kNumPhrases);
    gpu->extract(kpe::view_of(warm), {kp.data(), nullptr});
    std::printf("pipeline creation and first dispatch: %.2f s\n", seconds(t0));
  }
  {  // The walkers every timed batch repeats: many short sequences, and one
     // long one that spans two dispatches (within 200,000 frames, which keep
     // both extractions' indicators under 1.6 GB).
    kpe::MotionBatch check = batch_of(quick ? 16 : 256, 120);
    check.append("long", kpe::synthetic_walk(std::min<int64_t>(gpu->max_frames_per_dispatch() + 1000, 200000), 100));
    check_against_cpu(check, *gpu, cpu, settings);
  }
  // --quick: a few seconds on lavapipe, for the `bench` CTest label.
  const int repeats = quick ? 1 : 3;
  for (int64_t sequences : {1, 16, 256, 4096, 65536}) {
    if (quick && sequences > 256) break;
    const std::string label = std::to_string(sequences) + " x 120 frames";
    measure(label.c_str(), batch_of(sequences, 120), *gpu, cpu, repeats);
  }
  for (int64_t frames : {1000, 10000, 100000, 1000000}) {
    if (quick && frames > 10000) break;
    const std::string label = "1 x " + std::to_string(frames) + " frames";
    measure(label.c_str(), batch_of(1, frames), *gpu, cpu, repeats);
  }
  return 0;
}
