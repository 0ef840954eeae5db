#include "engine/kpg/activity.h"

namespace kpe {

ActivityTracker::ActivityTracker(const Catalog& catalog, std::span<const uint8_t> available, int min_run)
    : min_run_(min_run) {
  for (int c = 0; c < catalog.size(); ++c) {
    const PhraseType t = catalog[c].type;
    if (t == PhraseType::prpp || t == PhraseType::lop) continue;
    if (!available.empty() && !available[c]) continue;
    columns_.push_back({c, {}});
  }
}

void ActivityTracker::ended(Column& c, const std::optional<ValueRun>& run) const {
  if (run && run->value != 0 && run->frames.length() >= min_run_) c.active = true;
}

void ActivityTracker::add(const KpSequence& piece, int64_t first_frame) {
  for (int64_t i = 0; i < piece.frames; ++i)
    for (Column& c : columns_) ended(c, c.runs.feed(first_frame + i, piece.at(i, c.column)));
}

double ActivityTracker::finish(int64_t frames) {
  int active = 0;
  for (Column& c : columns_) {
    ended(c, c.runs.finish(frames));
    active += c.active;
  }
  return columns_.empty() ? 0.0 : static_cast<double>(active) / static_cast<double>(columns_.size());
}

double motion_activity(const KpSequence& seq, const Catalog& catalog,
                       std::span<const uint8_t> available, int min_run) {
  ActivityTracker tracker(catalog, available, min_run);
  tracker.add(seq, 0);
  return tracker.finish(seq.frames);
}

}  // namespace kpe
