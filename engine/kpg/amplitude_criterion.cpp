#include "engine/kpg/amplitude_criterion.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include "engine/base/error.h"
#include "engine/base/number_text.h"
#include "engine/base/shown_text.h"
#include "engine/motion/motion_plausibility.h"

namespace kpe {
namespace {

constexpr Criterion kCriteria[] = {Criterion::sign, Criterion::amplitude, Criterion::adaptive};

std::string type_choices() {
  std::string out;
  for (int t = 0; t < kNumPhraseTypes; ++t) out += (t ? ", " : "") + std::string(type_id(static_cast<PhraseType>(t)));
  return out;
}

}  // namespace

std::string_view criterion_id(Criterion c) {
  switch (c) {
    case Criterion::sign: return "sign";
    case Criterion::amplitude: return "amplitude";
    case Criterion::adaptive: return "adaptive";
  }
  return "sign";
}

Criterion criterion_from_id(std::string_view id) {
  for (Criterion c : kCriteria)
    if (criterion_id(c) == id) return c;
  throw InputError("--criterion " + shown_text(id) + ": not a criterion (sign, amplitude or adaptive)");
}

void parse_min_amplitude(std::string_view text, CriterionSettings& settings) {
  const size_t eq = text.find('=');
  if (eq == std::string_view::npos)
    throw InputError("--min-amplitude " + shown_text(text) + ": expected TYPE=VALUE (TYPE one of " + type_choices() +
                     ")");
  const std::string_view type = text.substr(0, eq), value = text.substr(eq + 1);
  int found = -1;
  for (int t = 0; t < kNumPhraseTypes; ++t)
    if (type_id(static_cast<PhraseType>(t)) == type) found = t;
  if (found < 0)
    throw InputError("--min-amplitude " + shown_text(text) + ": " + shown_text(type) + " is not a phrase type (" +
                     type_choices() + ")");
  double v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (value.empty() || ec != std::errc() || end != value.data() + value.size() || !std::isfinite(v) || v < 0)
    throw InputError("--min-amplitude " + shown_text(text) + ": " + shown_text(value) +
                     " is not a finite number >= 0 (metres; radians for lap)");
  settings.min_amplitude[found] = v;
}

double standing_height(const float* kp_joints, int64_t frames) {
  std::array<int, kNumJoints> identity{};
  for (int j = 0; j < kNumJoints; ++j) identity[j] = j;
  return median_chain_height(kp_joints, std::min(frames, kHeightFrames), kNumJoints, identity);
}

PerType min_amplitudes(const CriterionSettings& settings, double height) {
  PerType out{};
  if (settings.criterion == Criterion::sign) return out;
  const PerType& defaults = default_min_amplitude_per_height();
  for (int t = 0; t < kNumPhraseTypes; ++t) {
    const bool radians = static_cast<PhraseType>(t) == PhraseType::lap;
    out[t] = settings.min_amplitude[t].value_or(defaults[t] * (radians ? 1.0 : height));
  }
  return out;
}

bool run_counts(const AmplitudeRun& run, PhraseType type, const CriterionSettings& settings, const PerType& minimum,
                const PerType& intensity) {
  if (run.frames.length() < settings.min_run) return false;
  const int t = static_cast<int>(type);
  switch (settings.criterion) {
    case Criterion::sign: return true;
    case Criterion::amplitude: return run.amplitude >= minimum[t];
    case Criterion::adaptive:
      if (!is_differenced(type)) return run.amplitude >= minimum[t];
      return run.amplitude >= adaptive_minimum(minimum[t], intensity[t]);
  }
  return true;
}

double relation_margin(PhraseType type, const CriterionSettings& settings, const PerType& minimum,
                       double extraction_threshold) {
  if (settings.criterion == Criterion::sign) return 0.0;
  const double m = minimum[static_cast<int>(type)];
  return m > extraction_threshold ? m : 0.0;
}

}  // namespace kpe
