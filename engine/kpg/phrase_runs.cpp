#include "engine/kpg/phrase_runs.h"

namespace kpe {

std::vector<FrameRange> phrase_runs(const KpSequence& seq, int column, int sign, int min_run) {
  std::vector<FrameRange> runs;
  RunTracker tracker;
  auto keep = [&](const std::optional<ValueRun>& r) {
    if (r && r->value == sign && r->frames.length() >= min_run) runs.push_back(r->frames);
  };
  for (int64_t f = 0; f < seq.frames; ++f) keep(tracker.feed(f, seq.at(f, column)));
  keep(tracker.finish(seq.frames));
  return runs;
}

}  // namespace kpe
