// How busy a motion is: the fraction of its available dynamic phrases (PP,
// PDP, LAP, GVP) that have a run (phrase_runs.h) of either sign. Reported
// next to KPG accuracy, because accuracy alone rewards restless motion:
// jitter that flips every dynamic phrase back and forth hits many prompts.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/kpg/phrase_runs.h"

namespace kpe {

// motion_activity of a sequence that comes in pieces, in order: it holds the
// run open in each dynamic column and whether the column has had a run.
class ActivityTracker {
 public:
  // `available` has kNumPhrases entries (all available when empty).
  ActivityTracker(const Catalog& catalog, std::span<const uint8_t> available, int min_run);
  // The frames of the sequence from `first_frame` on.
  void add(const KpSequence& piece, int64_t first_frame);
  // After the last piece, of a sequence of `frames` frames.
  double finish(int64_t frames);

 private:
  struct Column {
    int column;
    RunTracker runs;
    bool active = false;
  };
  void ended(Column& c, const std::optional<ValueRun>& run) const;

  int min_run_;
  std::vector<Column> columns_;  // the available dynamic ones
};

// 0 when no dynamic phrase is available.
double motion_activity(const KpSequence& seq, const Catalog& catalog,
                       std::span<const uint8_t> available, int min_run);

}  // namespace kpe
