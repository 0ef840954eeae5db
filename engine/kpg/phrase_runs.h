// Runs of a phrase in a KP sequence: maximal stretches of consecutive frames
// on which one column has one sign, kept when at least `min_run` long (the
// paper's rule, appendix E.2, is 5 frames).
#pragma once

#include <cstdint>
#include <optional>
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

// A maximal stretch of frames on which a per-frame value holds.
struct ValueRun {
  int8_t value = 0;
  FrameRange frames;
  bool operator==(const ValueRun&) const = default;
};

// The maximal runs of a per-frame value, fed one frame at a time in order.
// A sequence may come in pieces (a long one is read and extracted in
// batches): the run open at the end of a piece goes on in the next, so the
// runs are those of the whole sequence however it is split.
class RunTracker {
 public:
  // Frame `frame` (0 first, then each next one) has `value`: the run this
  // frame ends, if any.
  std::optional<ValueRun> feed(int64_t frame, int8_t value) {
    if (frame > 0 && value == value_) return std::nullopt;
    std::optional<ValueRun> ended;
    if (frame > 0) ended = ValueRun{value_, {start_, frame - 1}};
    value_ = value;
    start_ = frame;
    return ended;
  }
  // The run open at the end of a sequence of `frames` frames (none when 0).
  std::optional<ValueRun> finish(int64_t frames) const {
    if (frames == 0) return std::nullopt;
    return ValueRun{value_, {start_, frames - 1}};
  }

 private:
  int8_t value_ = 0;
  int64_t start_ = 0;
};

// Every maximal run of `sign` in `column` with at least `min_run` frames, in
// time order.
std::vector<FrameRange> phrase_runs(const KpSequence& seq, int column, int sign, int min_run);

}  // namespace kpe
