// kpe kpg eval: a corpus of generated motions, one per prompt -> KPG samples
// and score. KP is extracted on the chosen device in batches; each motion's
// prompt is its /texts entry or, with a prompt file, the 0-based line number
// its /names entry holds (after an optional "rep{r}/" prefix).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/kp/catalog.h"
#include "engine/kpg/amplitude_criterion.h"
#include "engine/kpg/kpg_score.h"
#include "engine/kpg/motion_scorer.h"

namespace kpe {

struct KpgEvalRequest {
  std::string motions;   // corpus .h5
  std::string prompts;   // prompt file; empty: use /texts
  std::string device = "auto";
  Profile profile = Profile::paper;
  std::optional<double> threshold;
  int min_run = 5;
  // The criterion of the samples' hit and the score's per_type,
  // per_category and replications (`accuracy` is always the sign rule's).
  Criterion criterion = Criterion::sign;
  std::array<std::optional<double>, kNumPhraseTypes> min_amplitude{};  // --min-amplitude
  int64_t memory_budget = 256ll << 20;
  int threads = 0;
  bool quiet = false;  // no progress bar on a terminal
};

struct KpgEvalResult {
  std::vector<KpgSample> samples;  // corpus order
  KpgScore score;            // of the samples' hit, under `criterion`
  KpgScore sign_score;       // of hit_sign: the paper's rule
  KpgScore amplitude_score;  // of hit_amplitude: amplitude (adaptive when chosen)
  Criterion criterion = Criterion::sign;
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

// Fills the result's three scores from its samples.
void score_result(KpgEvalResult& result, const Catalog& catalog);

}  // namespace kpe
