// kpe kpg eval: a corpus of generated motions, one per prompt -> KPG samples
// and score. KP is extracted on the chosen device in batches; each motion's
// prompt is its /texts entry or, with a prompt file, the 0-based line number
// its /names entry holds (after an optional "rep{r}/" prefix).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/kpg/activity.h"
#include "engine/kpg/kpg_score.h"
#include "engine/kpg/prompt_eval.h"

namespace kpe {

struct KpgEvalRequest {
  std::string motions;   // corpus .h5
  std::string prompts;   // prompt file; empty: use /texts
  std::string device = "auto";
  Profile profile = Profile::paper;
  std::optional<double> threshold;
  int min_run = 5;
  int64_t memory_budget = 256ll << 20;
  int threads = 0;
  bool quiet = false;  // no progress bar on a terminal
};

struct KpgEvalResult {
  std::vector<KpgSample> samples;  // corpus order
  KpgScore score;
  std::string device;
  int min_run = 5;
  double seconds = 0.0;
  int64_t frames = 0;
};

// Errors: the corpus has no /texts and no prompt file is given; a /texts
// entry or prompt line does not parse ("FILE: sequence 'NAME': not a KPG
// prompt: '...'"); a /names entry is not a line number of the prompt file,
// or a replication does not hold every line of it exactly once; some but not all names are replications; --min-run below 1.
KpgEvalResult run_kpg_eval(const KpgEvalRequest& request);

// score_motion of a motion whose KP comes in pieces, in order (a long
// sequence is extracted in batches); its memory is fixed, whatever the
// sequence's length.
class MotionScorer {
 public:
  MotionScorer(const Prompt& target, const Catalog& catalog, const std::vector<uint8_t>& available, int min_run);
  // The frames of the motion from `first_frame` on.
  void add(const KpSequence& piece, int64_t first_frame);
  // After the last piece, of a motion of `frames` frames.
  KpgSample finish(const std::string& name, const std::string& prompt, int64_t frames);

 private:
  Prompt target_;
  ActivityTracker activity_;
  std::optional<PromptMatcher> matcher_;  // when every phrase of the target is available
};

// The sample of one extracted motion: its activity and, when every phrase
// of `target` is available, whether and where the prompt holds.
KpgSample score_motion(const std::string& name, const std::string& prompt, const Prompt& target,
                       const KpSequence& seq, const Catalog& catalog, const std::vector<uint8_t>& available,
                       int min_run);

// InputError "CONTEXT: sequence 'NAME': ..." unless all samples or none
// carry a replication (rep{r}/ names).
void check_replications(const std::string& context, const std::vector<KpgSample>& samples);

}  // namespace kpe
