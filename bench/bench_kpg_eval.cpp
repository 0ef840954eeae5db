// KPG evaluation end to end: a corpus of one synthetic walker per prompt (all
// 7,776 generated prompts by default, 120 frames each: 0.93 M frames) scored
// by run_kpg_eval, which reads the corpus, extracts its KP and evaluates
// every prompt. Before timing, the hits of the run are checked against a
// brute-force evaluation of the rules (every window of m frames tried) on
// KP extracted separately.
// With fewer motions the prompts are spread over all five blocks.
// Usage: bench_kpg_eval [--motions N] [--frames F] [--device D] [--repeats R] [--dir DIR]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <string>
#include <vector>

#include "bench/bench_check.h"
#include "engine/base/thread_pool.h"
#include "engine/kp/extract_cpu.h"
#include "engine/kpg/prompt_generation.h"
#include "engine/motion/synthetic_motion.h"
#include "host/hdf5/corpus_file.h"
#include "host/kpg/kpg_eval_run.h"

namespace {

constexpr const char* kBench = "bench_kpg_eval";
constexpr int m = 5;

struct Options {
  int64_t motions = 7776;
  int frames = 120;
  std::string device = "cpu";
  int repeats = 3;
  std::string dir = std::filesystem::temp_directory_path().string();
};

// Straight from the definitions, trying every window.
struct BruteForce {
  const int8_t* kp;
  int64_t frames;
  int8_t at(int64_t f, kpe::Clause c) const { return kp[f * kpe::kNumPhrases + c.column]; }
  bool window(int64_t i, int64_t len, kpe::Clause c) const {
    if (i < 0 || i + len > frames) return false;
    for (int64_t f = i; f < i + len; ++f)
      if (at(f, c) != c.sign) return false;
    return true;
  }
  bool run_starts(int64_t i, kpe::Clause c) const { return window(i, m, c) && (i == 0 || at(i - 1, c) != c.sign); }
  bool run_ends(int64_t e, kpe::Clause c) const { return window(e - m + 1, m, c) && (e + 1 == frames || at(e + 1, c) != c.sign); }
  bool holds(const kpe::Prompt& p) const {
    const kpe::Clause a = p.first, b = p.second, flipped{a.column, -a.sign};
    int64_t starts = 0;
    for (int64_t i = 0; i < frames; ++i) {
      switch (p.category) {
        case kpe::PromptCategory::single:
        case kpe::PromptCategory::repeat:
          if ((starts += run_starts(i, a)) >= p.repetitions) return true;
          break;
        case kpe::PromptCategory::flip:
          if (window(i, m, a) && window(i + m, m, flipped)) return true;
          break;
        case kpe::PromptCategory::sequence:
          for (int64_t e = 0; e < i; ++e)
            if (run_ends(e, a) && run_starts(i, b)) return true;
          break;
        case kpe::PromptCategory::simultaneous:
          if (window(i, m, a) && window(i, m, b)) return true;
          break;
      }
    }
    return false;
  }
};

kpe::CorpusData prompted_corpus(const Options& o) {
  const std::vector<kpe::Prompt> prompts = kpe::generate_prompts({});
  kpe::CorpusData data;
  data.skeleton = "kp17";
  data.num_joints = kpe::kNumJoints;
  for (int64_t n = 0; n < o.motions; ++n) {
    const std::vector<float> walk = kpe::synthetic_walk(o.frames, static_cast<uint64_t>(n) + 1);
    data.joints.insert(data.joints.end(), walk.begin(), walk.end());
    data.offsets.push_back(data.offsets.back() + o.frames);
    data.names.push_back("rep0/" + std::to_string(n));
    data.texts.push_back(kpe::prompt_text(prompts[static_cast<size_t>(n) * prompts.size() / static_cast<size_t>(o.motions)], kpe::Catalog::get(kpe::Profile::paper)));
  }
  return data;
}

void check_against_brute_force(const kpe::CorpusData& data, const kpe::KpgEvalResult& result) {
  kpe::MotionBatch batch;
  for (size_t n = 0; n < data.names.size(); ++n) {
    const int64_t begin = data.offsets[n], end = data.offsets[n + 1];
    batch.append(data.names[n], std::span<const float>(data.joints.data() + begin * kpe::kNumJoints * 3,
                                                       (end - begin) * kpe::kNumJoints * 3));
  }
  std::vector<int8_t> kp(static_cast<size_t>(batch.frames()) * kpe::kNumPhrases);
  kpe::ThreadPool pool(0);
  kpe::CpuExtractor({}, pool).extract(kpe::view_of(batch), {kp.data(), nullptr});
  int64_t hits = 0;
  for (size_t n = 0; n < data.names.size(); ++n) {
    const BruteForce brute{kp.data() + batch.offsets[n] * kpe::kNumPhrases, batch.offsets[n + 1] - batch.offsets[n]};
    const bool expected = brute.holds(result.samples[n].target);
    if (!result.samples[n].hit || *result.samples[n].hit != expected)
      kpe_bench::fail_check(kBench, "motion " + data.names[n] + " ('" + data.texts[n] + "'): hit " +
                                        (result.samples[n].hit ? std::to_string(*result.samples[n].hit) : "none") +
                                        ", brute force " + std::to_string(expected));
    hits += expected;
  }
  if (hits == 0 || hits == static_cast<int64_t>(data.names.size()))
    kpe_bench::fail_check(kBench, "every prompt " + std::string(hits ? "hit" : "missed") + ": the check tells nothing");
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "%s: %s needs a value\n", kBench, arg.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (arg == "--motions") o.motions = std::stoll(value());
    else if (arg == "--frames") o.frames = std::stoi(value());
    else if (arg == "--device") o.device = value();
    else if (arg == "--repeats") o.repeats = std::stoi(value());
    else if (arg == "--dir") o.dir = value();
    else {
      std::printf("Usage: %s [--motions N (7776)] [--frames F (120)] [--device cpu|vulkan|auto (cpu)]\n"
                  "       [--repeats R (3)] [--dir DIR (temp folder, for the corpus file)]\n"
                  "Times kpe kpg eval's run (read, extract, evaluate) over N synthetic walkers of F frames,\n"
                  "one per generated prompt, after checking its hits against a brute-force evaluation.\n", kBench);
      std::exit(arg == "--help" || arg == "-h" ? 0 : 2);
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const kpe::CorpusData data = prompted_corpus(o);
  const std::string path = (std::filesystem::path(o.dir) / ("bench_kpg_eval_" + std::to_string(getpid()) + ".h5")).string();
  kpe::write_corpus(path, data, true);
  kpe::KpgEvalRequest request;
  request.motions = path;
  request.device = o.device;
  double best = 1e300;
  kpe::KpgEvalResult result;
  for (int r = 0; r < std::max(1, o.repeats); ++r) {
    result = kpe::run_kpg_eval(request);
    if (r == 0) check_against_brute_force(data, result);
    best = std::min(best, result.seconds);
  }
  std::filesystem::remove(path);
  std::printf("%s: %lld prompts, %lld frames on %s: best of %d %.3f s (%.2f M frames/s), accuracy %.4f, activity %.4f\n",
              kBench, static_cast<long long>(o.motions), static_cast<long long>(result.frames), result.device.c_str(),
              std::max(1, o.repeats), best, result.frames / best / 1e6, result.score.accuracy, result.score.activity);
  return 0;
}
