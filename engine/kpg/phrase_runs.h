// Runs of a phrase in a KP sequence: maximal stretches of consecutive frames
// on which one column has one sign, kept when at least `min_run` long (the
// paper's rule, appendix E.2, is 5 frames).
#pragma once

#include <cstdint>
#include <vector>

#include "engine/kp/catalog.h"

namespace kpe {

// One motion's classes: `frames` rows of kNumPhrases int8 values.
struct KpSequence {
  const int8_t* kp = nullptr;
  int64_t frames = 0;
  int8_t at(int64_t frame, int column) const { return kp[frame * kNumPhrases + column]; }
};

struct FrameRange {
  int64_t first = 0, last = 0;  // inclusive
  int64_t length() const { return last - first + 1; }
  bool operator==(const FrameRange&) const = default;
};

// Every maximal run of `sign` in `column` with at least `min_run` frames, in
// time order.
std::vector<FrameRange> phrase_runs(const KpSequence& seq, int column, int sign, int min_run);

}  // namespace kpe
