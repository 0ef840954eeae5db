#include "engine/kpg/run_amplitude.h"

#include <algorithm>
#include <cmath>

namespace kpe {

bool is_differenced(PhraseType type) {
  return type == PhraseType::pp || type == PhraseType::pdp || type == PhraseType::lap || type == PhraseType::gvp;
}

AmplitudeRunTracker::AmplitudeRunTracker(PhraseType type, double margin)
    : differenced_(is_differenced(type)), velocity_(type == PhraseType::gvp), margin_(margin) {}

int8_t AmplitudeRunTracker::sign_of(int8_t kp, float indicator) const {
  if (differenced_ || margin_ <= 0) return kp;
  return std::fabs(static_cast<double>(indicator)) >= margin_ ? kp : 0;
}

// Extraction gives a sequence's first frame the change of its second (pp,
// pdp, lap: backward differences) and its last frame the velocity of the
// one before (gvp: forward differences). Those copies are not movement:
// the sum leaves them out, so a run's amplitude is the change it spans.
std::optional<AmplitudeRun> AmplitudeRunTracker::feed(int64_t frame, int8_t kp, float indicator) {
  const int8_t sign = sign_of(kp, indicator);
  const double size = std::fabs(static_cast<double>(indicator));
  const double change = frame == 0 && differenced_ && !velocity_ ? 0.0 : indicator;
  if (frame > 0 && sign == sign_) {
    sum_ += change;
    least_ = std::min(least_, size);
    last_ = indicator;
    return std::nullopt;
  }
  std::optional<AmplitudeRun> ended;
  if (frame > 0 && sign_ != 0) ended = AmplitudeRun{sign_, {start_, frame - 1}, differenced_ ? std::fabs(sum_) : least_};
  sign_ = sign;
  start_ = frame;
  sum_ = change;
  least_ = size;
  last_ = indicator;
  return ended;
}

std::optional<AmplitudeRun> AmplitudeRunTracker::finish(int64_t frames) const {
  if (frames == 0 || sign_ == 0) return std::nullopt;
  const double sum = velocity_ ? sum_ - last_ : sum_;  // the last frame's velocity is a copy
  return AmplitudeRun{sign_, {start_, frames - 1}, differenced_ ? std::fabs(sum) : least_};
}

}  // namespace kpe
