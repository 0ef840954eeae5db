// CPU extraction throughput over a synthetic corpus of sequences of 30-300
// frames. Before timing, each profile's output is checked: a sample of the
// sequences extracted again on one thread in reverse order must give the
// same classes, and a stationary pose must give class 0 in every differenced
// column (pp, pdp, lap, gvp).
// Usage: bench_extract_cpu [sequences] [threads] [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bench_check.h"
#include "engine/base/thread_pool.h"
#include "engine/kp/extract_cpu.h"
#include "engine/motion/synthetic_motion.h"

namespace {

constexpr const char* kBench = "bench_extract_cpu";
constexpr int64_t kSampleSequences = 32;

// Rows of sequence n of `batch` in a [frames, 392] array.
const int8_t* rows_of(const kpe::MotionBatch& batch, const std::vector<int8_t>& kp, int64_t n) {
  return kp.data() + batch.offsets[n] * kpe::kNumPhrases;
}

// Every k-th sequence of `corpus` (about kSampleSequences), last first, so
// each lands at another position of its batch than in the corpus.
std::vector<int64_t> sample_indices(const kpe::MotionBatch& corpus) {
  const int64_t step = std::max<int64_t>(1, corpus.sequences() / kSampleSequences);
  std::vector<int64_t> picked;
  for (int64_t n = 0; n < corpus.sequences(); n += step) picked.push_back(n);
  std::reverse(picked.begin(), picked.end());
  return picked;
}

void check_sample_on_one_thread(const kpe::MotionBatch& corpus, const std::vector<int8_t>& kp,
                                const kpe::ExtractSettings& settings) {
  const std::vector<int64_t> picked = sample_indices(corpus);
  kpe::MotionBatch sample;
  for (int64_t n : picked) {
    const int64_t begin = corpus.offsets[n], end = corpus.offsets[n + 1];
    sample.append(corpus.names[n], std::span<const float>(corpus.joints.data() + begin * kpe::kNumJoints * 3,
                                                          (end - begin) * kpe::kNumJoints * 3));
  }
  std::vector<int8_t> sample_kp(static_cast<size_t>(sample.frames()) * kpe::kNumPhrases);
  kpe::ThreadPool one_thread(1);
  kpe::CpuExtractor(settings, one_thread).extract(kpe::view_of(sample), {sample_kp.data(), nullptr});
  const kpe::Catalog& catalog = kpe::Catalog::get(settings.profile);
  for (size_t s = 0; s < picked.size(); ++s) {
    const int64_t n = picked[s];
    const std::string diff = kpe_bench::first_class_difference(
        catalog, rows_of(sample, sample_kp, static_cast<int64_t>(s)), rows_of(corpus, kp, n),
        corpus.offsets[n + 1] - corpus.offsets[n]);
    if (!diff.empty())
      kpe_bench::fail_check(kBench, "sequence " + corpus.names[n] + " differs from one thread in another order: " + diff);
  }
}

void check_stationary_pose(kpe::CpuExtractor& cpu, kpe::Profile profile) {
  const std::vector<float> walk = kpe::synthetic_walk(2, 5);
  const std::vector<float> pose(walk.begin(), walk.begin() + kpe::kNumJoints * 3);
  constexpr int kFrames = 12;
  kpe::MotionBatch still;
  std::vector<float> joints;
  for (int i = 0; i < kFrames; ++i) joints.insert(joints.end(), pose.begin(), pose.end());
  still.append("still", joints);
  std::vector<int8_t> kp(kFrames * kpe::kNumPhrases);
  cpu.extract(kpe::view_of(still), {kp.data(), nullptr});
  const kpe::Catalog& catalog = kpe::Catalog::get(profile);
  for (int i = 0; i < kFrames; ++i)
    for (int c = 0; c < kpe::kNumPhrases; ++c) {
      const kpe::PhraseType t = catalog[c].type;
      const bool differenced = t == kpe::PhraseType::pp || t == kpe::PhraseType::pdp ||
                               t == kpe::PhraseType::lap || t == kpe::PhraseType::gvp;
      if (differenced && kp[i * kpe::kNumPhrases + c] != 0)
        kpe_bench::fail_check(kBench, "stationary pose, frame " + std::to_string(i) + " (" + catalog[c].id() +
                                          "): class " + std::to_string(kp[i * kpe::kNumPhrases + c]) + ", expected 0");
    }
}

}  // namespace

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
    const kpe::ExtractSettings settings{profile, kpe::default_threshold(profile), {}};
    kpe::ThreadPool pool(threads);
    kpe::CpuExtractor cpu(settings, pool);
    cpu.extract(kpe::view_of(corpus), {kp.data(), nullptr});
    check_sample_on_one_thread(corpus, kp, settings);
    check_stationary_pose(cpu, profile);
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
