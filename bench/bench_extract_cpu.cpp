// CPU extraction throughput over a synthetic corpus of sequences of 30-300
// frames. Usage: bench_extract_cpu [sequences] [threads] [repeats]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/kp/extract_cpu.h"
#include "engine/motion/synthetic_motion.h"

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::printf("usage: bench_extract_cpu [sequences (4096)] [threads (0: all)] [repeats (3)]\n");
    return 0;
  }
  const int64_t sequences = argc > 1 ? std::atoll(argv[1]) : 4096;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const kpe::MotionBatch corpus = kpe::synthetic_corpus({sequences, 30, 300, 7});
  const int64_t frames = corpus.frames();
  std::vector<int8_t> kp(static_cast<size_t>(frames) * kpe::kNumPhrases);
  for (kpe::Profile profile : {kpe::Profile::paper, kpe::Profile::official}) {
    kpe::ThreadPool pool(threads);
    kpe::CpuExtractor cpu({profile, kpe::default_threshold(profile), {}}, pool);
    double best = 1e30;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      cpu.extract(kpe::view_of(corpus), {kp.data(), nullptr});
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("cpu %-8s threads=%d sequences=%lld frames=%lld  best %.3f s  %.2f M frames/s  %.0f sequences/s\n",
                std::string(kpe::profile_id(profile)).c_str(), threads, static_cast<long long>(sequences),
                static_cast<long long>(frames), best, frames / best / 1e6, sequences / best);
  }
  return 0;
}
