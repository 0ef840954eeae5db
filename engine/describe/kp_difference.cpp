#include "engine/describe/kp_difference.h"

#include <algorithm>

namespace kpe {

KpDifference kp_difference(const KpSequence& a, const KpSequence& b, int64_t max_ranges) {
  KpDifference d;
  const int64_t frames = std::min(a.frames, b.frames);
  std::vector<RunTracker> runs(kNumPhrases);
  int64_t ranges = 0;
  const auto keep = [&](const std::optional<ValueRun>& run, int c) {
    if (run && run->value != 0) {
      d.columns[c].push_back(run->frames);
      ++ranges;
    }
  };
  int64_t f = 0;
  for (; f < frames && ranges < max_ranges; ++f)
    for (int c = 0; c < kNumPhrases; ++c) keep(runs[c].feed(f, a.at(f, c) != b.at(f, c) ? 1 : 0), c);
  for (int c = 0; c < kNumPhrases; ++c) keep(runs[c].finish(f), c);
  d.compared_frames = f;
  return d;
}

}  // namespace kpe
