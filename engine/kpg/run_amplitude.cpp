#include "engine/kpg/run_amplitude.h"

#include <algorithm>
#include <cmath>

namespace kpe {

bool is_differenced(PhraseType type) {
  return type == PhraseType::pp || type == PhraseType::pdp || type == PhraseType::lap || type == PhraseType::gvp;
}

AmplitudeRunTracker::AmplitudeRunTracker(PhraseType type, double margin)
    : differenced_(is_differenced(type)), margin_(margin) {}

int8_t AmplitudeRunTracker::sign_of(int8_t kp, float indicator) const {
  if (differenced_ || margin_ <= 0) return kp;
  return std::fabs(static_cast<double>(indicator)) >= margin_ ? kp : 0;
}

std::optional<AmplitudeRun> AmplitudeRunTracker::feed(int64_t frame, int8_t kp, float indicator) {
  const int8_t sign = sign_of(kp, indicator);
  const double size = std::fabs(static_cast<double>(indicator));
  if (frame > 0 && sign == sign_) {
    if (differenced_) sum_ += indicator;
    else least_ = std::min(least_, size);
    return std::nullopt;
  }
  std::optional<AmplitudeRun> ended;
  if (frame > 0 && sign_ != 0) ended = finish(frame);
  sign_ = sign;
  start_ = frame;
  sum_ = indicator;
  least_ = size;
  return ended;
}

std::optional<AmplitudeRun> AmplitudeRunTracker::finish(int64_t frames) const {
  if (frames == 0 || sign_ == 0) return std::nullopt;
  return AmplitudeRun{sign_, {start_, frames - 1}, differenced_ ? std::fabs(sum_) : least_};
}

}  // namespace kpe
