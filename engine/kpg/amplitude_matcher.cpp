#include "engine/kpg/amplitude_matcher.h"

namespace kpe {

AmplitudeMatcher::AmplitudeMatcher(const Prompt& target, const Catalog& catalog, std::span<const uint8_t> available,
                                   const CriterionSettings& settings, double threshold, double height)
    : query_(query_of(target)), settings_(settings), minimum_(min_amplitudes(settings, height)) {
  for (const Clause& c : query_.clauses) {
    const PhraseType type = catalog[c.column].type;
    clauses_.push_back({c.column, type, AmplitudeRunTracker(type, 0.0),
                        AmplitudeRunTracker(type, relation_margin(type, settings, minimum_, threshold)), {}, {}});
  }
  if (settings.criterion == Criterion::adaptive) intensity_.emplace(catalog, available);
}

void AmplitudeMatcher::keep(std::vector<AmplitudeRun>& kept, const std::optional<AmplitudeRun>& run) const {
  if (run && run->frames.length() >= settings_.min_run) kept.push_back(*run);
}

void AmplitudeMatcher::add(const KpSequence& piece, const float* indicators, int64_t first_frame) {
  for (ClauseColumn& c : clauses_)
    for (int64_t i = 0; i < piece.frames; ++i) {
      const int64_t f = first_frame + i;
      const int8_t kp = piece.at(i, c.column);
      const float indicator = indicators[i * kNumPhrases + c.column];
      keep(c.sign_kept, c.sign_runs.feed(f, kp, indicator));
      keep(c.amplitude_kept, c.amplitude_runs.feed(f, kp, indicator));
    }
  if (intensity_) intensity_->add(piece, indicators, first_frame);
}

AmplitudeMatches AmplitudeMatcher::finish(int64_t frames) {
  const PerType intensity = intensity_ ? intensity_->finish(frames) : PerType{};
  std::vector<std::vector<AmplitudeRun>> sign, amplitude;
  for (ClauseColumn& c : clauses_) {
    keep(c.sign_kept, c.sign_runs.finish(frames));
    keep(c.amplitude_kept, c.amplitude_runs.finish(frames));
    sign.push_back(c.sign_kept);
    std::vector<AmplitudeRun>& counting = amplitude.emplace_back();
    for (const AmplitudeRun& r : c.amplitude_kept)
      if (run_counts(r, c.type, settings_, minimum_, intensity)) counting.push_back(r);
  }
  const auto first = [&](const std::vector<std::vector<AmplitudeRun>>& runs) -> std::optional<QueryMatch> {
    const std::vector<QueryMatch> m = query_matches(query_, runs, settings_.min_run, 1);
    if (m.empty()) return std::nullopt;
    return m.front();
  };
  return {first(sign), first(amplitude)};
}

}  // namespace kpe
