// Extraction throughput on a Vulkan device (lavapipe here) against the CPU
// path: batches of 1 .. 65,536 sequences of 120 frames, and single sequences
// of 10^3 .. 10^6 frames. Kernel time comes from GPU timestamps; upload and
// download are the host copies into and out of the device buffers.
// Usage: bench_extract_vulkan [--quick] [--device vulkan:N]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "engine/kp/extract_cpu.h"
#include "engine/motion/synthetic_motion.h"
#include "host/extract/vulkan_extractor.h"

namespace {

using Clock = std::chrono::steady_clock;

kpe::MotionBatch batch_of(int64_t sequences, int64_t frames) {
  kpe::MotionBatch batch;
  // A few distinct walkers repeated: generating 65,536 would dominate the run.
  std::vector<std::vector<float>> walks;
  for (int s = 0; s < 8; ++s) walks.push_back(kpe::synthetic_walk(frames, 100 + s));
  for (int64_t n = 0; n < sequences; ++n) batch.append("s" + std::to_string(n), walks[n % 8]);
  return batch;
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
  const int repeats = quick ? 1 : 3;
  for (int64_t sequences : {1, 16, 256, 4096, 65536}) {
    if (quick && sequences > 4096) break;
    const std::string label = std::to_string(sequences) + " x 120 frames";
    measure(label.c_str(), batch_of(sequences, 120), *gpu, cpu, repeats);
  }
  for (int64_t frames : {1000, 10000, 100000, 1000000}) {
    if (quick && frames > 100000) break;
    const std::string label = "1 x " + std::to_string(frames) + " frames";
    measure(label.c_str(), batch_of(1, frames), *gpu, cpu, repeats);
  }
  return 0;
}
