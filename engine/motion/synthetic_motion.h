// Procedural KP-form motion: a parametric walker (gait phase, arm swing, knee
// bend, turning, bobbing, idle stretches) with seeded variety. It is the
// embedded default corpus of `kpe sample` and the workload of the benchmarks;
// tests use it as realistic random input.
#pragma once

#include <cstdint>

#include "engine/motion/motion.h"

namespace kpe {

struct SyntheticCorpusSpec {
  int64_t sequences = 256;
  int min_frames = 30;
  int max_frames = 300;
  uint64_t seed = 1;
};

MotionBatch synthetic_corpus(const SyntheticCorpusSpec& spec);

// One walker sequence of `frames` frames, [frames, 17, 3].
std::vector<float> synthetic_walk(int64_t frames, uint64_t seed);

}  // namespace kpe
