// A sequence's own motion intensity, what the adaptive criterion
// (amplitude_criterion.h) measures runs against: per dynamic type (pp,
// pdp, lap, gvp), the largest amplitude of any run, of any length, in any
// available column of that type (so that it does not depend on --min-run
// and the run index of `kpe find` can hold it). Relations have none (0).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/phrase_runs.h"

namespace kpe {

// Fed a sequence in pieces, in order (as ActivityTracker): it holds the run
// open in each dynamic column, never the frames.
class IntensityTracker {
 public:
  // `available` has kNumPhrases entries (all available when empty).
  IntensityTracker(const Catalog& catalog, std::span<const uint8_t> available);
  // The frames of the sequence from `first_frame` on, with their indicators
  // ([piece.frames, kNumPhrases]).
  void add(const KpSequence& piece, const float* indicators, int64_t first_frame);
  // After the last piece, of a sequence of `frames` frames.
  PerType finish(int64_t frames);

 private:
  struct Column {
    int column;
    int type;
    AmplitudeRunTracker runs;
  };
  void ended(const Column& c, const std::optional<AmplitudeRun>& run);

  std::vector<Column> columns_;  // the available dynamic ones
  PerType intensity_{};
};

}  // namespace kpe
