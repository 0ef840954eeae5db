// Procedural KP-form motion: a parametric walker (gait phase, arm swing, knee
// bend, turning, bobbing, idle stretches) with seeded variety. It is the
// embedded default corpus of `kpe sample` and the workload of the benchmarks;
// tests use it as realistic random input.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/motion/motion.h"

namespace kpe {

struct SyntheticCorpusSpec {
  int64_t sequences = 256;
  int min_frames = 30;
  int max_frames = 300;
  uint64_t seed = 1;
};

MotionBatch synthetic_corpus(const SyntheticCorpusSpec& spec);

// The sequences of synthetic_corpus one at a time, in order, each handed
// to `sink` (its name and joints [frames, 17, 3]) as it is made, so that a
// writer can stream a corpus of any size (`kpe sample`).
using SyntheticSequenceSink = std::function<void(const std::string& name, std::vector<float> joints)>;
void for_each_synthetic_sequence(const SyntheticCorpusSpec& spec, const SyntheticSequenceSink& sink);
// The frames of all of them, without making them.
int64_t synthetic_corpus_frames(const SyntheticCorpusSpec& spec);

// One walker sequence of `frames` frames, [frames, 17, 3].
std::vector<float> synthetic_walk(int64_t frames, uint64_t seed);

}  // namespace kpe
