// Where two KP sequences of one motion differ (an original and its decoded,
// interpolated or modified form): per column, the stretches of frames whose
// classes differ, over the frames both have.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/kpg/phrase_runs.h"

namespace kpe {

struct KpDifference {
  // [kNumPhrases]: the maximal runs of frames on which the column's classes
  // differ, in time order.
  std::vector<std::vector<FrameRange>> columns = std::vector<std::vector<FrameRange>>(kNumPhrases);
  // The frames compared: the shorter sequence's, or fewer when more than
  // `max_ranges` ranges were found (the ranges open then end there).
  int64_t compared_frames = 0;
};

KpDifference kp_difference(const KpSequence& a, const KpSequence& b, int64_t max_ranges = INT64_MAX);

}  // namespace kpe
