#include "engine/kpg/motion_intensity.h"

#include <algorithm>

namespace kpe {

IntensityTracker::IntensityTracker(const Catalog& catalog, std::span<const uint8_t> available) {
  for (int c = 0; c < catalog.size(); ++c) {
    const PhraseType type = catalog[c].type;
    if (is_differenced(type) && (available.empty() || available[c]))
      columns_.push_back({c, static_cast<int>(type), AmplitudeRunTracker(type, 0.0)});
  }
}

void IntensityTracker::ended(const Column& c, const std::optional<AmplitudeRun>& run) {
  if (run) intensity_[c.type] = std::max(intensity_[c.type], run->amplitude);
}

void IntensityTracker::add(const KpSequence& piece, const float* indicators, int64_t first_frame) {
  for (Column& c : columns_)
    for (int64_t i = 0; i < piece.frames; ++i)
      ended(c, c.runs.feed(first_frame + i, piece.at(i, c.column), indicators[i * kNumPhrases + c.column]));
}

PerType IntensityTracker::finish(int64_t frames) {
  for (const Column& c : columns_) ended(c, c.runs.finish(frames));
  return intensity_;
}

}  // namespace kpe
