#include "engine/kpg/motion_scorer.h"

#include "engine/base/error.h"
#include "engine/base/shown_text.h"

namespace kpe {
namespace {

bool evaluable(const Prompt& p, const std::vector<uint8_t>& available) {
  return available[p.first.column] && (!p.is_pair() || available[p.second.column]);
}

}  // namespace

void check_replications(const std::string& context, const std::vector<KpgSample>& samples) {
  if (samples.empty()) return;
  const bool first = samples.front().replication >= 0;
  for (const KpgSample& s : samples)
    if ((s.replication >= 0) != first)
      throw InputError(context + ": sequence " + shown_text(s.name) + ": " +
                       (first ? "not named rep{r}/... like the sequences before it"
                              : "named rep{r}/... but the sequences before it are not"));
}

MotionScorer::MotionScorer(const Prompt& target, const Catalog& catalog, const std::vector<uint8_t>& available,
                           const SampleScoring& scoring, double height)
    : target_(target), criterion_(scoring.criteria.criterion),
      activity_(catalog, available, scoring.criteria.min_run) {
  if (!evaluable(target, available)) return;
  matcher_.emplace(target, scoring.criteria.min_run);
  // The amplitude criterion is reported under every criterion: adaptive
  // when chosen, amplitude otherwise.
  CriterionSettings amplitude = scoring.criteria;
  if (amplitude.criterion == Criterion::sign) amplitude.criterion = Criterion::amplitude;
  amplitude_matcher_.emplace(target, catalog, available, amplitude, scoring.threshold, height);
}

void MotionScorer::add(const KpSequence& piece, const float* indicators, int64_t first_frame) {
  activity_.add(piece, first_frame);
  if (matcher_) matcher_->add(piece, first_frame);
  if (amplitude_matcher_) amplitude_matcher_->add(piece, indicators, first_frame);
}

KpgSample MotionScorer::finish(const std::string& name, const std::string& prompt, int64_t frames) {
  KpgSample s;
  s.name = name;
  s.prompt = prompt;
  s.target = target_;
  s.replication = replication_of(name);
  s.activity = activity_.finish(frames);
  if (!matcher_) return s;
  // The sign rule's frames are PromptMatcher's, as before amplitudes; the
  // query over the sign runs finds the same match (run_matching.h) and
  // gives its amplitude.
  const std::optional<FrameRange> sign_frames = matcher_->finish(frames);
  const AmplitudeMatches m = amplitude_matcher_->finish(frames);
  s.hit_sign = sign_frames.has_value();
  s.hit_amplitude = m.amplitude.has_value();
  const bool by_sign = criterion_ == Criterion::sign;
  s.hit = by_sign ? s.hit_sign : s.hit_amplitude;
  if (by_sign) {
    s.frames = sign_frames;
    if (m.sign) s.amplitude = m.sign->amplitude;
  } else if (m.amplitude) {
    s.frames = m.amplitude->frames;
    s.amplitude = m.amplitude->amplitude;
  }
  return s;
}

KpgSample score_motion(const std::string& name, const std::string& prompt, const Prompt& target,
                       const KpSequence& seq, const float* indicators, double height, const Catalog& catalog,
                       const std::vector<uint8_t>& available, const SampleScoring& scoring) {
  MotionScorer scorer(target, catalog, available, scoring, height);
  scorer.add(seq, indicators, 0);
  return scorer.finish(name, prompt, seq.frames);
}

}  // namespace kpe
