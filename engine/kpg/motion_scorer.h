// How one generated motion scores against its KPG prompt, whatever device
// extracted its KP: the sample (activity, hit and frames under the sign rule
// and under an amplitude criterion, the match's amplitude), fed in pieces.
// `kpe kpg eval` (host/kpg/kpg_eval_run) and kpe.kpg run it over a corpus.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/kpg/activity.h"
#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/amplitude_matcher.h"
#include "engine/kpg/kpg_score.h"
#include "engine/kpg/prompt_eval.h"

namespace kpe {

// How a motion's sample is scored.
struct SampleScoring {
  CriterionSettings criteria;  // the chosen criterion, min_run, --min-amplitude
  double threshold = 1e-4;     // the extraction threshold
};

// score_motion of a motion whose KP and indicators come in pieces, in order
// (a long sequence is extracted in batches); its memory is fixed but for
// the runs of the prompt's columns (at most frames / min_run each).
class MotionScorer {
 public:
  // `height`: the body's standing height (standing_height of its first
  // frames), which scales the minimum amplitudes.
  MotionScorer(const Prompt& target, const Catalog& catalog, const std::vector<uint8_t>& available,
               const SampleScoring& scoring, double height);
  // The frames of the motion from `first_frame` on, with their indicators
  // ([piece.frames, kNumPhrases]).
  void add(const KpSequence& piece, const float* indicators, int64_t first_frame);
  // After the last piece, of a motion of `frames` frames.
  KpgSample finish(const std::string& name, const std::string& prompt, int64_t frames);

 private:
  Prompt target_;
  Criterion criterion_;
  ActivityTracker activity_;
  std::optional<PromptMatcher> matcher_;             // when every phrase of the target is available
  std::optional<AmplitudeMatcher> amplitude_matcher_;  // likewise
};

// The sample of one extracted motion: its activity and, when every phrase
// of `target` is available, whether and where the prompt holds under each
// criterion, with the amplitude of the match.
KpgSample score_motion(const std::string& name, const std::string& prompt, const Prompt& target,
                       const KpSequence& seq, const float* indicators, double height, const Catalog& catalog,
                       const std::vector<uint8_t>& available, const SampleScoring& scoring);

// InputError "CONTEXT: sequence 'NAME': ..." unless all samples or none
// carry a replication (rep{r}/ names).
void check_replications(const std::string& context, const std::vector<KpgSample>& samples);

}  // namespace kpe
