// The KPG metric over scored samples: accuracy over the evaluated prompts, by
// phrase type and by category, over replications (mean and 95% interval,
// 1.96 sigma / sqrt(R) with the population sigma, as text-to-motion papers
// compute it), and the mean activity.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/kpg/phrase_runs.h"
#include "engine/kpg/prompt.h"

namespace kpe {

struct KpgSample {
  std::string name;
  std::string prompt;
  Prompt target;
  std::optional<bool> hit;           // nullopt: a phrase is unavailable for the skeleton
  std::optional<FrameRange> frames;  // where it holds
  int replication = -1;              // r of a "rep{r}/..." name, else -1
  double activity = 0.0;
  // `hit` and `frames` follow the chosen criterion; these, when evaluated:
  std::optional<bool> hit_sign;       // under the paper's sign rule
  std::optional<bool> hit_amplitude;  // under the amplitude criterion (adaptive when chosen)
  std::optional<double> amplitude;    // the smallest run amplitude of the match in `frames`
};

struct AccuracyCount {
  double accuracy = 0.0;
  int64_t count = 0;  // evaluated prompts
};

struct ReplicationSummary {
  double mean = 0.0, conf_interval = 0.0;
  int64_t count = 0;  // replications
};

struct KpgScore {
  double accuracy = 0.0;
  int64_t evaluated = 0, not_evaluated = 0;
  // A prompt counts once under each distinct type among its clauses.
  std::map<std::string, AccuracyCount> per_type;
  std::map<std::string, AccuracyCount> per_category;
  std::optional<ReplicationSummary> replications;  // when samples carry replications
  double activity = 0.0;  // mean over motions
};

// The score of the samples' `hit` (or of another of their hits: hit_sign,
// hit_amplitude).
KpgScore score_samples(const std::vector<KpgSample>& samples, const Catalog& catalog,
                       std::optional<bool> KpgSample::*hit = &KpgSample::hit);

// r from a name "rep{r}/...", -1 for any other name.
int replication_of(const std::string& name);

}  // namespace kpe
