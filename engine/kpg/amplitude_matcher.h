// A KPG prompt matched with its runs' amplitudes (run_amplitude.h), over a
// sequence that comes in pieces, in order: under the paper's sign rule (the
// amplitude of what evaluate_prompt finds) and under an amplitude criterion
// (amplitude or adaptive, amplitude_criterion.h), at once. It keeps the
// runs of at least min_run frames of the prompt's columns until finish (at
// most frames / min_run each) and, for adaptive, the motion's intensity.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/motion_intensity.h"
#include "engine/kpg/phrase_query.h"
#include "engine/kpg/run_matching.h"

namespace kpe {

struct AmplitudeMatches {
  std::optional<QueryMatch> sign;       // the earliest under the sign rule
  std::optional<QueryMatch> amplitude;  // the earliest under the amplitude criterion
};

class AmplitudeMatcher {
 public:
  // `settings.criterion` is amplitude or adaptive; `threshold` the
  // extraction threshold; `height` the body's standing height (metres).
  AmplitudeMatcher(const Prompt& target, const Catalog& catalog, std::span<const uint8_t> available,
                   const CriterionSettings& settings, double threshold, double height);
  // The frames of the sequence from `first_frame` on, with their indicators
  // ([piece.frames, kNumPhrases]).
  void add(const KpSequence& piece, const float* indicators, int64_t first_frame);
  // After the last piece, of a sequence of `frames` frames.
  AmplitudeMatches finish(int64_t frames);

 private:
  struct ClauseColumn {
    int column;
    PhraseType type;
    AmplitudeRunTracker sign_runs, amplitude_runs;
    std::vector<AmplitudeRun> sign_kept, amplitude_kept;  // of at least min_run frames
  };
  void keep(std::vector<AmplitudeRun>& kept, const std::optional<AmplitudeRun>& run) const;

  PhraseQuery query_;
  CriterionSettings settings_;
  PerType minimum_;
  std::vector<ClauseColumn> clauses_;  // query_.clauses' columns, in order
  std::optional<IntensityTracker> intensity_;  // adaptive only
};

}  // namespace kpe
